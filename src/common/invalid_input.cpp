#include "energy_dwa_local_planner/common/invalid_input.hpp"

#include <cmath>
#include <cstdio>

namespace edwa {

InvalidInput::InvalidInput(const std::string& field, const std::string& value,
                           const std::string& expected)
    : std::invalid_argument(field + " = " + value + ": expected " + expected) {}

std::string formatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

void requireFinite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InvalidInput(field, formatNumber(value), "a finite number");
}

void requirePositive(double value, const std::string& field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InvalidInput(field, formatNumber(value), "a finite value > 0");
}

void requireNonNegative(double value, const std::string& field) {
  if (!std::isfinite(value) || value < 0.0)
    throw InvalidInput(field, formatNumber(value), "a finite value >= 0");
}

void requireInRange(double value, double lo, double hi, const std::string& field) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw InvalidInput(field, formatNumber(value),
                       "a finite value in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
}

}  // namespace edwa
