#include "energy_dwa_local_planner/planning/mlp_torque_predictor.hpp"

#include <algorithm>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

const std::array<const char*, 7>& MlpTorquePredictor::providedInputs() {
  static const std::array<const char*, 7> names{"v", "omega", "v_dot", "omega_dot", "r_x", "r_y", "m"};
  return names;
}

namespace {

const MlpModel& checkedTorqueModel(const MlpModel& model) {
  if (model.task() != MlpTask::kTorque)
    throw InvalidInput(model.origin() + ": task", std::string("'") + toString(model.task()) + "'",
                       "'torque' (model 2: wheel torques for the energy critic)");
  const auto& provided = MlpTorquePredictor::providedInputs();
  for (const MlpFeature& f : model.inputs())
    if (std::find(provided.begin(), provided.end(), f.name) == provided.end())
      throw InvalidInput(model.origin() + ": inputs", "'" + f.name + "'",
                         "inputs among v, omega, v_dot, omega_dot, r_x, r_y, m (what the energy critic provides)");
  for (const char* out : {"tau_r", "tau_l"})
    if (model.outputIndex(out) < 0)
      throw InvalidInput(model.origin() + ": outputs", std::to_string(model.outputCount()) + " outputs without " + out,
                         "outputs tau_r and tau_l (N*m)");
  return model;
}

}  // namespace

MlpTorquePredictor::MlpTorquePredictor(const MlpModel& model, const VehicleSpec& vehicle,
                                       const ResistanceParams& resistance, int max_batch)
    : origin_(model.origin()),
      evaluator_(checkedTorqueModel(model), max_batch),
      fallback_(vehicle, resistance),
      out_right_(model.outputIndex("tau_r")),
      out_left_(model.outputIndex("tau_l")) {
  for (std::size_t s = 0; s < row_.size(); ++s) row_[s] = model.inputIndex(providedInputs()[s]);
  setLoad(vehicle.own);
}

MlpTorquePredictor::MlpTorquePredictor(const std::string& model_path, const VehicleSpec& vehicle,
                                       const ResistanceParams& resistance, int max_batch)
    : MlpTorquePredictor(MlpModel::load(model_path), vehicle, resistance, max_batch) {}

void MlpTorquePredictor::setLoad(const InertialParams& loaded) {
  fallback_.setLoad(loaded);
  // The load's features are the same for every point: write them once into all columns.
  Eigen::MatrixXf& x = evaluator_.inputs();
  if (row_[kRx] >= 0) x.row(row_[kRx]).setConstant(static_cast<float>(loaded.com_x_m));
  if (row_[kRy] >= 0) x.row(row_[kRy]).setConstant(static_cast<float>(loaded.com_y_m));
  if (row_[kMass] >= 0) x.row(row_[kMass]).setConstant(static_cast<float>(loaded.mass_kg));
}

int MlpTorquePredictor::predict(int n, const MotionPoints& in, float* tau_right, float* tau_left) {
  Eigen::MatrixXf& x = evaluator_.inputs();
  const int chunk = static_cast<int>(evaluator_.maxBatch());
  const float* motion[4] = {in.v, in.w, in.v_dot, in.w_dot};
  int fell_back = 0;
  for (int start = 0; start < n; start += chunk) {
    const int m = std::min(chunk, n - start);
    for (int s = 0; s < 4; ++s)
      if (row_[s] >= 0) x.row(row_[s]).head(m) = Eigen::Map<const Eigen::RowVectorXf>(motion[s] + start, m);
    const int invalid = evaluator_.evaluate(m);
    const Eigen::MatrixXf& y = evaluator_.outputs();
    for (int i = 0; i < m; ++i) tau_right[start + i] = y(out_right_, i), tau_left[start + i] = y(out_left_, i);
    if (invalid == 0) continue;
    const ValidityFlags& ok = evaluator_.valid();
    for (int i = 0; i < m; ++i) {
      if (ok[i]) continue;
      const int k = start + i;
      fallback_.predict(1, {in.v + k, in.w + k, in.v_dot + k, in.w_dot + k}, tau_right + k, tau_left + k);
      ++fell_back;
    }
  }
  fallbacks_total_ += static_cast<std::uint64_t>(fell_back);
  return fell_back;
}

}  // namespace edwa
