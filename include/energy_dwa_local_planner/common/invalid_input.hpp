// InvalidInput: the one exception type for bad parameters, files and loads.
// Its message always names the field, the value and what was expected, e.g.
//   "loads[1].mass_kg = -2: expected a finite value > 0"
#pragma once

#include <stdexcept>
#include <string>

namespace edwa {

class InvalidInput : public std::invalid_argument {
 public:
  InvalidInput(const std::string& field, const std::string& value, const std::string& expected);
  explicit InvalidInput(const std::string& message) : std::invalid_argument(message) {}
};

// Shortest round-trip text of a number, for error messages ("0.1", "nan", "-inf").
std::string formatNumber(double value);

// Validation helpers: each throws InvalidInput naming `field` when the check fails.
void requireFinite(double value, const std::string& field);
void requirePositive(double value, const std::string& field);     // finite and > 0
void requireNonNegative(double value, const std::string& field);  // finite and >= 0
void requireInRange(double value, double lo, double hi, const std::string& field);  // finite, lo..hi

}  // namespace edwa
