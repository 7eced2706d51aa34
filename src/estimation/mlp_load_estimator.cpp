#include "energy_dwa_local_planner/estimation/mlp_load_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

namespace {

constexpr const char* kProvided[] = {"v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l", "m"};

const MlpModel& checkedComModel(const MlpModel& model, const MlpEstimatorParams& p) {
  if (model.task() != MlpTask::kCom)
    throw InvalidInput(model.origin() + ": task", std::string("'") + toString(model.task()) + "'",
                       "'com' (model 1: the CoM from motion and torques)");
  for (const MlpFeature& f : model.inputs())
    if (std::find(std::begin(kProvided), std::end(kProvided), f.name) == std::end(kProvided))
      throw InvalidInput(model.origin() + ": inputs", "'" + f.name + "'",
                         "inputs among v, omega, v_dot, omega_dot, tau_r, tau_l, m (what the estimator provides)");
  for (const char* out : {"r_x", "r_y"})
    if (model.outputIndex(out) < 0)
      throw InvalidInput(model.origin() + ": outputs", std::to_string(model.outputCount()) + " outputs without " + out,
                         "outputs r_x and r_y (m)");
  if (model.inputIndex("m") >= 0 && !(p.known_mass_kg > 0.0))
    throw InvalidInput("known_mass_kg", formatNumber(p.known_mass_kg),
                       "the known total mass (> 0 kg): " + model.origin() + " takes the mass m as an input");
  return model;
}

}  // namespace

void MlpEstimatorParams::validate(const std::string& p) const {
  requirePositive(sample_period_s, p + ".sample_period_s");
  requireNonNegative(known_mass_kg, p + ".known_mass_kg");
  requireInRange(derivative_half_window, 1, 50, p + ".derivative_half_window");
  requireInRange(derivative_order, 1, 2 * derivative_half_window, p + ".derivative_order");
  requireNonNegative(min_speed_mps, p + ".min_speed_mps");
  requireInRange(min_samples, 1, 1e6, p + ".min_samples");
  requireNonNegative(turning_threshold_rps, p + ".turning_threshold_rps");
  requireInRange(min_turning_samples, 0, 1e6, p + ".min_turning_samples");
}

MlpLoadEstimator::MlpLoadEstimator(const MlpEstimatorParams& params, const VehicleSpec& vehicle)
    : MlpLoadEstimator(params, vehicle,
                       MlpModel::load(params.model_path.empty() ? defaultModelPath("model1_paper.json") : params.model_path)) {}

MlpLoadEstimator::MlpLoadEstimator(const MlpEstimatorParams& params, const VehicleSpec& vehicle, const MlpModel& model)
    : params_((params.validate(), params)),
      vehicle_(vehicle),
      origin_(model.origin()),
      evaluator_(checkedComModel(model, params), 1),
      filter_(params.derivative_half_window, params.derivative_order, params.sample_period_s),
      out_x_(model.outputIndex("r_x")),
      out_y_(model.outputIndex("r_y")) {
  for (int s = 0; s < kSources; ++s) row_[s] = model.inputIndex(kProvided[s]);
  needs_derivatives_ = row_[kVDot] >= 0 || row_[kWDot] >= 0;
  ring_.resize(4, filter_.windowSize());
  window_.resize(filter_.windowSize());
  if (row_[kMass] >= 0) evaluator_.inputs()(row_[kMass], 0) = static_cast<float>(params_.known_mass_kg);
  reset();
}

void MlpLoadEstimator::reset() {
  filled_ = head_ = used_ = invalid_ = turning_ = seen_ = 0;
  sum_x_ = sum_y_ = sum_xx_ = sum_yy_ = 0.0;
  first_t_ = last_t_ = 0.0;
}

void MlpLoadEstimator::evaluate(double v, double w, double v_dot, double w_dot, double tau_r, double tau_l) {
  if (std::abs(v) < params_.min_speed_mps) return;
  Eigen::MatrixXf& x = evaluator_.inputs();
  const double value[6] = {v, w, v_dot, w_dot, tau_r, tau_l};
  for (int s = 0; s < 6; ++s)
    if (row_[s] >= 0) x(row_[s], 0) = static_cast<float>(value[s]);
  if (evaluator_.evaluate(1) > 0) {
    ++invalid_;
    return;
  }
  const double rx = evaluator_.outputs()(out_x_, 0), ry = evaluator_.outputs()(out_y_, 0);
  ++used_;
  sum_x_ += rx, sum_y_ += ry, sum_xx_ += rx * rx, sum_yy_ += ry * ry;
  turning_ += std::abs(w) > params_.turning_threshold_rps;
}

void MlpLoadEstimator::add(const MotionSample& s) {
  if (seen_++ == 0) first_t_ = s.t_s;
  last_t_ = s.t_s;
  if (!needs_derivatives_) {
    evaluate(s.velocity.v_mps, s.velocity.omega_rps, 0.0, 0.0, s.torque_nm.right, s.torque_nm.left);
    return;
  }
  const int size = filter_.windowSize();
  ring_.col(head_) << s.velocity.v_mps, s.velocity.omega_rps, s.torque_nm.right, s.torque_nm.left;
  head_ = (head_ + 1) % size;
  if (filled_ < size) ++filled_;
  if (filled_ < size) return;
  // Oldest first: the ring from head_ on.
  double d[2];
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < size; ++i) window_[i] = ring_(c, (head_ + i) % size);
    d[c] = filter_.derivative(window_.data());
  }
  const int centre = (head_ + filter_.halfWindow() + 1) % size;
  evaluate(ring_(0, centre), ring_(1, centre), d[0], d[1], ring_(2, centre), ring_(3, centre));
}

bool MlpLoadEstimator::converged() const {
  return used_ >= params_.min_samples && turning_ >= params_.min_turning_samples;
}

LoadEstimate MlpLoadEstimator::estimate() const {
  LoadEstimate out;
  out.method = method();
  out.samples = used_;
  out.window_s = seen_ > 0 ? last_t_ - first_t_ + params_.sample_period_s : 0.0;
  const bool mass_known = params_.known_mass_kg > 0.0;
  out.inertial.mass_kg = mass_known ? params_.known_mass_kg : vehicle_.own.mass_kg;
  out.inertial.inertia_com_kgm2 = vehicle_.own.inertia_com_kgm2 * out.inertial.mass_kg / vehicle_.own.mass_kg;
  out.com_x_identified = turning_ >= params_.min_turning_samples;
  if (used_ == 0) {
    out.inertial.com_x_m = vehicle_.own.com_x_m, out.inertial.com_y_m = vehicle_.own.com_y_m;
    out.quality = EstimateQuality::kBad;
    out.outcome = EstimateOutcome::kTooLittleData;
    out.status = "no moving sample yet (" + std::to_string(invalid_) + " invalid)";
    return out;
  }
  const double n = used_, mx = sum_x_ / n, my = sum_y_ / n;
  const double half_l = 0.5 * vehicle_.body_length_m, half_w = 0.5 * vehicle_.body_width_m;  // CoM on the platform
  out.inertial.com_x_m = std::clamp(mx, -half_l, half_l);
  out.inertial.com_y_m = std::clamp(my, -half_w, half_w);
  out.covariance(0, 0) = mass_known ? 0.0 : vehicle_.own.mass_kg * vehicle_.own.mass_kg;  // not estimated: ± its size
  out.covariance(1, 1) = std::max(0.0, sum_xx_ / n - mx * mx);
  out.covariance(2, 2) = std::max(0.0, sum_yy_ / n - my * my);
  out.covariance(3, 3) = out.inertial.inertia_com_kgm2 * out.inertial.inertia_com_kgm2;
  out.quality = used_ >= params_.min_samples ? EstimateQuality::kWeak : EstimateQuality::kBad;
  char buf[240];
  std::snprintf(buf, sizeof(buf), "r_x %.3f, r_y %.3f m (spread %.3f, %.3f) averaged over %d samples (%d invalid); %s%s",
                out.inertial.com_x_m, out.inertial.com_y_m, out.comXStd(), out.comYStd(), used_, invalid_,
                mass_known ? "mass given" : "mass not estimated (the unloaded vehicle's)",
                out.com_x_identified ? "" : "; r_x not identified (too little turning)");
  out.status = buf;
  return out;
}

}  // namespace edwa
