// Noise types 1-3 (DESIGN.md §6): the paper leaves them vague; this is our definition, used by the
// datasets, the simulator's sensor noise and every benchmark. Zero-mean Gaussian noise on each
// measured signal with σ a fraction of that signal's standard deviation: type 1 is 1 % on wheel
// and body velocities (encoders) and 5 % on torques (motor current); types 2 and 3 multiply those
// σ by 1.1 and 1.2 (the paper's "+10 %" and "+20 %"); `stress` by 4. Accelerations are never
// noised directly: they are derived from the noisy velocities, as on a robot.
#pragma once

#include <string>

namespace edwa {

enum class NoiseType { kNone = 0, kType1 = 1, kType2 = 2, kType3 = 3, kStress = 4 };

struct NoiseFractions {
  double velocity = 0.0;  // σ / std of each velocity signal
  double torque = 0.0;    // σ / std of each torque signal
};

NoiseFractions noiseFractions(NoiseType type);
// "none", "1", "2", "3", "stress" (also "type1".."type3", "0", "4"); InvalidInput otherwise.
NoiseType parseNoiseType(const std::string& text, const std::string& field);
std::string toString(NoiseType type);
// The definition in words, for dataset metadata and reports.
std::string noiseDefinition(NoiseType type);

}  // namespace edwa
