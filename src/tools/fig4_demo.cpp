// fig4_demo: the paper's Fig. 4 open-loop check. Equal torques on both wheels, CoM_g on the
// axis, to the left and to the right (m_g 150 kg, I_zg 6 kg·m², b 0.4 m, r 0.1 m, r_x 0.1 m).
// Prints the three end poses; --csv writes the paths (t, case, x, y, θ, v, ω).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/rk4_integrator.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace {

void usage() {
  std::cout << "usage: fig4_demo [--config FILE] [--torque NM] [--duration S] [--csv FILE]\n"
               "  --config    SGV config (default: the package's config/sgv.yaml)\n"
               "  --torque    torque on each wheel, N·m (default 1.0)\n"
               "  --duration  open-loop run time, s (default 5)\n"
               "  --csv       also write the three paths to FILE\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = edwa::defaultSgvConfigPath();
  std::string csv_path;
  double torque_nm = 1.0;
  double duration_s = 5.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "fig4_demo: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--config") config_path = value();
    else if (arg == "--csv") csv_path = value();
    else if (arg == "--torque") torque_nm = std::atof(value().c_str());
    else if (arg == "--duration") duration_s = std::atof(value().c_str());
    else if (arg == "-h" || arg == "--help") { usage(); return 0; }
    else { std::cerr << "fig4_demo: unknown argument " << arg << "\n"; usage(); return 2; }
  }

  try {
    edwa::requirePositive(duration_s, "--duration");
    edwa::requireFinite(torque_nm, "--torque");
    const edwa::SgvConfig config = edwa::loadSgvConfig(config_path);
    const edwa::VehicleSpec& fig4 = config.vehicle("fig4_open_loop");
    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      if (!csv) throw edwa::InvalidInput("--csv", "'" + csv_path + "'", "a writable file");
      csv << "t_s,case,com_y_m,x_m,y_m,theta_rad,v_mps,omega_rps\n";
    }

    std::printf("Fig. 4 open loop: m_g %.0f kg, I_zg %.1f kg·m², b %.2f m, r %.2f m, r_x %.2f m, "
                "tau_r = tau_l = %.2f N·m for %.1f s (ideal eq. 6, RK4, dt 1 ms)\n",
                fig4.own.mass_kg, fig4.own.inertia_com_kgm2, fig4.drive.half_track_m,
                fig4.drive.wheel_radius_m, fig4.own.com_x_m, torque_nm, duration_s);
    const double dt = 1e-3;
    const int steps = static_cast<int>(std::lround(duration_s / dt));
    const double com_y[3] = {0.0, 0.1, -0.1};
    const char* label[3] = {"CoM on axis  (r_y =  0.0 m)", "CoM left     (r_y = +0.1 m)",
                            "CoM right    (r_y = -0.1 m)"};
    for (int c = 0; c < 3; ++c) {
      edwa::InertialParams p = fig4.own;
      p.com_y_m = com_y[c];
      const edwa::KineticModel model(p, fig4.drive);
      edwa::VehicleState s;
      for (int k = 0; k < steps; ++k) {
        if (csv && k % 100 == 0)
          csv << k * dt << ',' << c << ',' << com_y[c] << ',' << s.x_m << ',' << s.y_m << ','
              << s.theta_rad << ',' << s.v_mps << ',' << s.omega_rps << '\n';
        s = edwa::rk4Step(model, s, {torque_nm, torque_nm}, dt);
      }
      std::printf("  %s  end pose: x = %7.3f m  y = %+7.3f m  theta = %+7.2f deg\n", label[c], s.x_m,
                  s.y_m, s.theta_rad * 180.0 / M_PI);
    }
    if (csv) std::printf("paths written to %s\n", csv_path.c_str());
  } catch (const edwa::InvalidInput& err) {
    std::cerr << "fig4_demo: " << err.what() << "\n";
    return 2;
  }
  return 0;
}
