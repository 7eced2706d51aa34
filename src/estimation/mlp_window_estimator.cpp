#include "energy_dwa_local_planner/estimation/mlp_window_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

namespace {

const MlpModel& checkedWindowModel(const MlpModel& model, const MlpWindowParams& p) {
  if (!model.windowed())
    throw InvalidInput(model.origin() + ": window", "none (a per-sample model)",
                       "a windowed model 1 (edwa_mlp version 2 with a window; per-sample models are method mlp)");
  if (model.task() != MlpTask::kCom)
    throw InvalidInput(model.origin() + ": task", std::string("'") + toString(model.task()) + "'",
                       "'com' (model 1: the CoM from motion and torques)");
  for (const MlpFeature& f : model.inputs())
    if (MotionWindow::signalIndex(f.signal) < 0)
      throw InvalidInput(model.origin() + ": inputs", "'" + f.name + "'",
                         "binned v, omega, v_dot, omega_dot, tau_r, tau_l (what the window provides)");
  for (const char* out : {"r_x", "r_y"})
    if (model.outputIndex(out) < 0)
      throw InvalidInput(model.origin() + ": outputs", std::to_string(model.outputCount()) + " outputs without " + out,
                         "outputs r_x and r_y (m), optionally m (kg)");
  for (const MlpFeature& f : model.outputs())
    if (f.name != "r_x" && f.name != "r_y" && f.name != "m")
      throw InvalidInput(model.origin() + ": outputs", "'" + f.name + "'", "r_x, r_y and optionally m");
  if (std::abs(model.window().period_s - p.sample_period_s) > 1e-9 * p.sample_period_s)
    throw InvalidInput("sample_period_s", formatNumber(p.sample_period_s),
                       formatNumber(model.window().period_s) + " s, the sample period " + model.origin() +
                           " was trained with");
  return model;
}

}  // namespace

void MlpWindowParams::validate(const std::string& p) const {
  requirePositive(sample_period_s, p + ".sample_period_s");
  requireNonNegative(turning_threshold_rps, p + ".turning_threshold_rps");
  requireInRange(min_turning_samples, 0, 1e6, p + ".min_turning_samples");
  requirePositive(max_start_speed_mps, p + ".max_start_speed_mps");
}

MlpWindowEstimator::MlpWindowEstimator(const MlpWindowParams& params, const VehicleSpec& vehicle)
    : MlpWindowEstimator(params, vehicle,
                         MlpModel::load(params.model_path.empty() ? defaultModelPath("model1_window.json")
                                                                  : params.model_path)) {}

MlpWindowEstimator::MlpWindowEstimator(const MlpWindowParams& params, const VehicleSpec& vehicle, const MlpModel& model)
    : params_((params.validate(), params)),
      vehicle_(vehicle),
      origin_(model.origin()),
      window_(checkedWindowModel(model, params).window()),
      evaluator_(model, 1),
      out_x_(model.outputIndex("r_x")),
      out_y_(model.outputIndex("r_y")),
      out_m_(model.outputIndex("m")),
      residual_std_(model.window().residual_std) {
  for (const MlpFeature& f : model.inputs()) {
    signal_.push_back(MotionWindow::signalIndex(f.signal));
    bin_.push_back(f.bin);
  }
  reset();
}

void MlpWindowEstimator::reset() {
  window_.reset();
  evaluated_ = valid_ = missed_start_ = false;
  start_speed_ = 0.0;
  rx_ = ry_ = m_ = 0.0;
  seen_ = 0;
  first_t_ = last_t_ = 0.0;
}

void MlpWindowEstimator::add(const MotionSample& s) {
  if (evaluated_ || missed_start_) return;
  if (seen_++ == 0) {
    first_t_ = s.t_s;
    start_speed_ = std::abs(s.velocity.v_mps);
    missed_start_ = !(start_speed_ <= params_.max_start_speed_mps);
  }
  last_t_ = s.t_s;
  if (window_.add(s)) evaluate();
}

void MlpWindowEstimator::evaluate() {
  Eigen::MatrixXf& x = evaluator_.inputs();
  for (std::size_t i = 0; i < signal_.size(); ++i)
    x(static_cast<Eigen::Index>(i), 0) = static_cast<float>(window_.binned()(signal_[i], bin_[i]));
  evaluated_ = true;
  valid_ = evaluator_.evaluate(1) == 0;
  if (!valid_) return;
  rx_ = evaluator_.outputs()(out_x_, 0);
  ry_ = evaluator_.outputs()(out_y_, 0);
  m_ = out_m_ >= 0 ? evaluator_.outputs()(out_m_, 0) : vehicle_.own.mass_kg;
}

LoadEstimate MlpWindowEstimator::estimate() const {
  LoadEstimate out;
  out.method = method();
  out.samples = window_.count();
  out.window_s = seen_ > 0 ? last_t_ - first_t_ + params_.sample_period_s : 0.0;
  out.com_x_identified = window_.turning(params_.turning_threshold_rps) >= params_.min_turning_samples;
  out.inertial = vehicle_.own;
  if (!evaluated_ || !valid_) {
    out.quality = EstimateQuality::kBad;
    out.outcome = EstimateOutcome::kTooLittleData;
    char buf[200];
    if (missed_start_)
      std::snprintf(buf, sizeof(buf),
                    "the motion's start was missed (first sample at |v| %.3f m/s, above max_start_speed_mps %.3f): "
                    "the window model needs the manoeuvre from standstill", start_speed_, params_.max_start_speed_mps);
    else if (!evaluated_)
      std::snprintf(buf, sizeof(buf), "window not full yet: %d of %d samples", window_.count(), window_.spec().samples);
    else
      std::snprintf(buf, sizeof(buf), "the window's inputs or the model's outputs were not finite");
    out.status = buf;
    return out;
  }
  const double half_l = 0.5 * vehicle_.body_length_m, half_w = 0.5 * vehicle_.body_width_m;  // CoM on the platform
  const bool has_mass = out_m_ >= 0;
  // A mass below the unloaded vehicle's is impossible: clamp to it.
  out.inertial.mass_kg = std::max(m_, vehicle_.own.mass_kg);
  out.inertial.com_x_m = std::clamp(rx_, -half_l, half_l);
  out.inertial.com_y_m = std::clamp(ry_, -half_w, half_w);
  out.inertial.inertia_com_kgm2 = vehicle_.own.inertia_com_kgm2 * out.inertial.mass_kg / vehicle_.own.mass_kg;
  const double sm = has_mass ? residual_std_[out_m_] : vehicle_.own.mass_kg;  // not estimated: ± its size
  out.covariance(0, 0) = sm * sm;
  out.covariance(1, 1) = static_cast<double>(residual_std_[out_x_]) * residual_std_[out_x_];
  out.covariance(2, 2) = static_cast<double>(residual_std_[out_y_]) * residual_std_[out_y_];
  out.covariance(3, 3) = out.inertial.inertia_com_kgm2 * out.inertial.inertia_com_kgm2;
  out.quality = EstimateQuality::kWeak;
  char buf[240];
  std::snprintf(buf, sizeof(buf), "r_x %.3f, r_y %.3f m (model spread %.3f, %.3f), %s from a %.2f s window (%d samples)",
                out.inertial.com_x_m, out.inertial.com_y_m, out.comXStd(), out.comYStd(),
                has_mass ? "mass estimated" : "mass not estimated (the unloaded vehicle's)", windowSeconds(),
                window_.count());
  out.status = buf;
  return out;
}

}  // namespace edwa
