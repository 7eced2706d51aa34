// dataset_excitation: how much each sample of a dataset shows the CoM (issue 17, Table 1), by eq. 6
// (comTorqueSensitivity, regressor.hpp) on the sample's clean signals and true load.
//
//   dataset_excitation --data DIR/sim_noise1.json [--out PREFIX]
//
// writes PREFIX.{bin,json} (default DIR/sim_noise1_excitation), a dataset of the same samples and
// episode ids with two columns: s_rx and s_ry, the larger wheel's |∂τ/∂r_x| and |∂τ/∂r_y| in N·m per
// m of CoM offset; its sidecar names the dataset it belongs to (`of`: its SHA-256) and the vehicle's
// wheel radius and half track. scripts/excitation.py turns them into Table 1's exciting samples.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/regressor.hpp"
#include "energy_dwa_local_planner/learning/dataset_file.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace {

void usage() {
  std::cout << "usage: dataset_excitation --data DATASET.json [--out PREFIX]\n"
               "  --data   a dataset sidecar of make_dataset (its .bin beside it)\n"
               "  --out    output prefix (default: the dataset's, with _excitation)\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string data_path, out_prefix;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw edwa::InvalidInput(arg, "missing", "a value");
        return argv[++i];
      };
      if (arg == "-h" || arg == "--help") {
        usage();
        return 0;
      } else if (arg == "--data") {
        data_path = value();
      } else if (arg == "--out") {
        out_prefix = value();
      } else {
        throw edwa::InvalidInput("argument", "'" + arg + "'", "an option of dataset_excitation --help");
      }
    }
    if (data_path.empty()) throw edwa::InvalidInput("--data", "missing", "a dataset sidecar (.json)");
    const std::filesystem::path data(data_path);
    if (out_prefix.empty()) out_prefix = (data.parent_path() / (data.stem().string() + "_excitation")).string();

    const YAML::Node side = YAML::LoadFile(data_path);
    // The dataset's vehicle: its SGV config and preset as the sidecar names them; the package's
    // config when that file is not on this machine (a dataset made in another checkout).
    std::string sgv_path = side["config"]["sgv"] ? side["config"]["sgv"].as<std::string>() : "";
    if (sgv_path.empty() || !std::filesystem::exists(sgv_path)) {
      std::cerr << "dataset_excitation: " << data_path << " names SGV config '" << sgv_path
                << "', not here: using " << edwa::defaultSgvConfigPath() << "\n";
      sgv_path = edwa::defaultSgvConfigPath();
    }
    const std::string vehicle_name = side["config"]["vehicle"] ? side["config"]["vehicle"].as<std::string>() : "";
    const edwa::DriveGeometry drive = edwa::loadSgvConfig(sgv_path).vehicle(vehicle_name).drive;

    const edwa::Dataset in = edwa::readDataset(data_path);  // checks sizes and the SHA-256
    const auto& v = in.column("v_true").values;
    const auto& w = in.column("omega_true").values;
    const auto& v_dot = in.column("v_dot_true").values;
    const auto& w_dot = in.column("omega_dot_true").values;
    const auto& r_x = in.column("r_x").values;
    const auto& r_y = in.column("r_y").values;
    const auto& m = in.column("m").values;
    edwa::Dataset out;
    out.episode = in.episode;
    out.columns = {{"s_rx", "N*m/m", "the larger wheel's |d tau / d r_x| by eq. 6, clean signals, true load", {}},
                   {"s_ry", "N*m/m", "the larger wheel's |d tau / d r_y| by eq. 6, clean signals, true load", {}}};
    out.columns[0].values.reserve(in.size());
    out.columns[1].values.reserve(in.size());
    for (std::size_t k = 0; k < in.size(); ++k) {
      const edwa::InertialParams load{m[k], r_x[k], r_y[k], 0.0};  // (I_G does not enter the derivative)
      const edwa::ComSensitivity s = edwa::comTorqueSensitivity(load, drive, {v[k], w[k]}, {v_dot[k], w_dot[k]});
      out.columns[0].values.push_back(static_cast<float>(s.to_com_x_nm_per_m));
      out.columns[1].values.push_back(static_cast<float>(s.to_com_y_nm_per_m));
    }
    const std::string of = side["sha256"].as<std::string>();
    const edwa::DatasetFiles files = edwa::writeDataset(out_prefix, out, [&](edwa::JsonWriter& j) {
      j.field("of", of);
      j.field("of_file", data.filename().string());
      j.field("wheel_radius_m", drive.wheel_radius_m);
      j.field("half_track_m", drive.half_track_m);
      j.field("sgv_config", sgv_path);
      j.field("vehicle", vehicle_name);
    });
    std::cout << "dataset_excitation: " << in.size() << " samples of " << data.filename().string() << " -> "
              << files.json_path << "\n";
    return 0;
  } catch (const std::exception& err) {
    std::cerr << "dataset_excitation: " << err.what() << "\n";
    return 2;
  }
}
