#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/regressor.hpp"

namespace edwa {
namespace {

TEST(Regressor, TimesTrueParametersReproducesModelTorques) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const DriveGeometry drive{0.1, 0.38};
  for (int trial = 0; trial < 200; ++trial) {
    const InertialParams p{120.0 + 50.0 * unit(rng), 0.25 * unit(rng), 0.25 * unit(rng), 5.0 + 3.0 * unit(rng)};
    const KineticModel model(p, drive);
    const BodyVelocity u{1.5 * unit(rng), 1.0 * unit(rng)};
    const BodyAcceleration a{1.0 * unit(rng), 2.0 * unit(rng)};
    const WheelPair tau = model.inverse(u, a);
    const Eigen::Vector2d lhs = inertialRegressor(u, a) * parameterVector(p);
    const Eigen::Vector2d rhs = model.generalizedForce(tau);
    EXPECT_NEAR(lhs.x(), rhs.x(), 1e-9);
    EXPECT_NEAR(lhs.y(), rhs.y(), 1e-9);
  }
}

TEST(Regressor, FrictionColumnsAbsorbDrivetrainFriction) {
  // Drivetrain friction only (no rolling loads): Y θ + Y_f θ_f = (1/r)[1 1; b −b] τ_motor.
  const DriveGeometry drive{0.1, 0.38};
  const InertialParams p{140.0, 0.12, -0.07, 6.5};
  Resistance res;
  res.viscous_nm_s_per_rad = 0.05;
  res.coulomb_nm = 0.2;
  const KineticModel model(p, drive, res);
  const Eigen::Vector4d theta_f(0.05, 0.2, 0.05, 0.2);  // [c_v,r, c_c,r, c_v,l, c_c,l]
  for (const BodyVelocity u : {BodyVelocity{0.6, 0.0}, BodyVelocity{0.3, 0.8}, BodyVelocity{-0.4, -0.5},
                               BodyVelocity{0.0, 0.6}}) {
    const BodyAcceleration a{0.3, -0.4};
    const WheelPair tau = model.inverse(u, a);
    const Eigen::Vector2d lhs = inertialRegressor(u, a) * parameterVector(p) +
                                frictionRegressor(u, drive, res.wheel_eps_rps) * theta_f;
    const Eigen::Vector2d rhs = model.generalizedForce(tau);
    EXPECT_NEAR(lhs.x(), rhs.x(), 1e-9);
    EXPECT_NEAR(lhs.y(), rhs.y(), 1e-9);
  }
}

// The rolling columns plus the friction columns reproduce the full lossy inverse dynamics.
TEST(Regressor, WithRollingColumnsReproducesTheLossyModelExactly) {
  const SgvConfig& cfg = test::shippedConfig();
  const VehicleSpec& sgv = cfg.vehicle();
  const Eigen::MatrixXd map = supportLoadMap(sgv);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    BoxLoad load = cfg.load("table5_container", 0.4 * unit(rng), 0.2 * unit(rng), 0.09);
    load.mass_kg = 40.0 + 30.0 * unit(rng);
    const LoadedVehicle lv = composeLoads(sgv, {load});
    const KineticModel model(lv.inertial, sgv.drive, Resistance::fromStaticLoads(cfg.resistance, sgv, lv.inertial));
    const BodyVelocity u{1.2 * unit(rng), 1.0 * unit(rng)};
    const BodyAcceleration a{unit(rng), 2.0 * unit(rng)};
    const Eigen::Vector4d theta = parameterVector(lv.inertial);
    const Eigen::Vector4d theta_f(cfg.resistance.viscous_nm_s_per_rad, cfg.resistance.coulomb_nm,
                                  cfg.resistance.viscous_nm_s_per_rad, cfg.resistance.coulomb_nm);
    const Eigen::Vector2d lhs = inertialRegressor(u, a) * theta +
                                rollingRegressor(u, sgv, map, cfg.resistance) * theta.head<3>() +
                                frictionRegressor(u, sgv.drive, cfg.resistance.wheel_speed_smoothing_rps) * theta_f;
    const Eigen::Vector2d rhs = model.generalizedForce(model.inverse(u, a));
    EXPECT_NEAR(lhs.x(), rhs.x(), 1e-9);
    EXPECT_NEAR(lhs.y(), rhs.y(), 1e-9);
  }
}

// Table 1's excitation (scripts/excitation.py reads it through dataset_excitation): against
// central differences of eq. 6's inverse dynamics in the CoM, m and I_G held.
TEST(Regressor, ComTorqueSensitivityIsTheLargerWheelsDerivativeOfEq6) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const DriveGeometry drive{0.1, 0.38};
  for (int trial = 0; trial < 300; ++trial) {
    const InertialParams p{130.0 + 50.0 * unit(rng), 0.25 * unit(rng), 0.15 * unit(rng), 5.0 + 3.0 * unit(rng)};
    const BodyVelocity u{0.75 + 0.75 * unit(rng), unit(rng)};
    const BodyAcceleration a{unit(rng), 2.0 * unit(rng)};
    const ComSensitivity s = comTorqueSensitivity(p, drive, u, a);
    const double h = 1e-6;
    for (const bool along_x : {true, false}) {
      InertialParams hi = p, lo = p;
      (along_x ? hi.com_x_m : hi.com_y_m) += h;
      (along_x ? lo.com_x_m : lo.com_y_m) -= h;
      const WheelPair th = KineticModel(hi, drive).inverse(u, a), tl = KineticModel(lo, drive).inverse(u, a);
      const double numeric = std::max(std::abs(th.right - tl.right), std::abs(th.left - tl.left)) / (2 * h);
      EXPECT_NEAR(along_x ? s.to_com_x_nm_per_m : s.to_com_y_nm_per_m, numeric, 1e-5 * (1.0 + numeric))
          << (along_x ? "r_x" : "r_y") << " trial " << trial;
    }
  }
  // Straight at constant speed: no sample of it shows the CoM. Accelerating straight shows r_y
  // only, (r m / 2) v̇ / b; turning at constant speed r_x only, (r m / 2)(ω² + |ω v| / b).
  const InertialParams p{100.0, 0.2, -0.1, 5.0};
  const ComSensitivity straight = comTorqueSensitivity(p, drive, {0.8, 0.0}, {0.0, 0.0});
  EXPECT_EQ(straight.to_com_x_nm_per_m, 0.0);
  EXPECT_EQ(straight.to_com_y_nm_per_m, 0.0);
  const ComSensitivity accelerating = comTorqueSensitivity(p, drive, {0.5, 0.0}, {1.0, 0.0});
  EXPECT_EQ(accelerating.to_com_x_nm_per_m, 0.0);
  EXPECT_NEAR(accelerating.to_com_y_nm_per_m, 0.05 * 100.0 * 1.0 / 0.38, 1e-12);
  const ComSensitivity turning = comTorqueSensitivity(p, drive, {0.5, 0.6}, {0.0, 0.0});
  EXPECT_NEAR(turning.to_com_x_nm_per_m, 0.05 * 100.0 * (0.36 + 0.3 / 0.38), 1e-12);
  EXPECT_EQ(turning.to_com_y_nm_per_m, 0.0);
}

TEST(Regressor, ParameterVectorRoundTrips) {
  const InertialParams p{133.0, -0.06, 0.08, 7.25};
  const Eigen::Vector4d theta = parameterVector(p);
  EXPECT_DOUBLE_EQ(theta[0], 133.0);
  EXPECT_DOUBLE_EQ(theta[3], p.inertiaAboutP());
  const InertialParams back = inertialParams(theta);
  EXPECT_NEAR(back.mass_kg, p.mass_kg, 1e-12);
  EXPECT_NEAR(back.com_x_m, p.com_x_m, 1e-15);
  EXPECT_NEAR(back.com_y_m, p.com_y_m, 1e-15);
  EXPECT_NEAR(back.inertia_com_kgm2, p.inertia_com_kgm2, 1e-12);
}

// Straight motion cannot excite r_x: its column (−ω², ω v) is zero when ω = 0 (DESIGN.md §4.2).
TEST(Regressor, StraightMotionLeavesComXUnexcited) {
  const InertialRegressor y = inertialRegressor({0.8, 0.0}, {0.4, 0.0});
  EXPECT_EQ(y.col(1).norm(), 0.0);
  EXPECT_GT(y.col(0).norm(), 0.0);
  EXPECT_GT(y.col(2).norm(), 0.0);
}

}  // namespace
}  // namespace edwa
