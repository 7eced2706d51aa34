#include "energy_dwa_local_planner/common/noise_type.hpp"

#include <cstdio>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

NoiseFractions noiseFractions(NoiseType type) {
  constexpr double kVelocity = 0.01, kTorque = 0.05;  // type 1
  switch (type) {
    case NoiseType::kNone: return {0.0, 0.0};
    case NoiseType::kType1: return {kVelocity, kTorque};
    case NoiseType::kType2: return {1.1 * kVelocity, 1.1 * kTorque};
    case NoiseType::kType3: return {1.2 * kVelocity, 1.2 * kTorque};
    case NoiseType::kStress: return {4.0 * kVelocity, 4.0 * kTorque};
  }
  return {};
}

NoiseType parseNoiseType(const std::string& text, const std::string& field) {
  if (text == "none" || text == "0") return NoiseType::kNone;
  if (text == "1" || text == "type1") return NoiseType::kType1;
  if (text == "2" || text == "type2") return NoiseType::kType2;
  if (text == "3" || text == "type3") return NoiseType::kType3;
  if (text == "stress" || text == "4") return NoiseType::kStress;
  throw InvalidInput(field, "'" + text + "'", "none, 1, 2, 3 or stress");
}

std::string toString(NoiseType type) {
  switch (type) {
    case NoiseType::kNone: return "none";
    case NoiseType::kType1: return "1";
    case NoiseType::kType2: return "2";
    case NoiseType::kType3: return "3";
    case NoiseType::kStress: return "stress";
  }
  return "?";
}

std::string noiseDefinition(NoiseType type) {
  const NoiseFractions f = noiseFractions(type);
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "noise type %s: zero-mean Gaussian noise on each measured signal, sigma = %.4g x that "
                "signal's standard deviation for wheel and body velocities and %.4g x for torques; "
                "accelerations are derived from the noisy velocities, never noised directly",
                toString(type).c_str(), f.velocity, f.torque);
  return buf;
}

}  // namespace edwa
