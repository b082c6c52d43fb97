// The checks of options structs' Check(): each throws std::invalid_argument naming the option as the
// command line spells it and the value it got. NaN fails every check.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace colmapx {

template <typename T>
[[noreturn]] void ThrowInvalidOption(const std::string& option, const std::string& requirement, T value) {
  std::ostringstream message;
  message << "--" << option << " must be " << requirement << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}

template <typename T>
void CheckOptionPositive(const std::string& option, T value) {
  if (!(value > 0)) ThrowInvalidOption(option, "> 0", value);
}

template <typename T>
void CheckOptionNonNegative(const std::string& option, T value) {
  if (!(value >= 0)) ThrowInvalidOption(option, ">= 0", value);
}

inline void CheckOptionFiniteNonNegative(const std::string& option, double value) {
  if (!(value >= 0 && std::isfinite(value))) ThrowInvalidOption(option, "finite and >= 0", value);
}

// lower <= value <= upper.
template <typename T>
void CheckOptionInRange(const std::string& option, T value, T lower, T upper) {
  if (!(value >= lower && value <= upper)) {
    std::ostringstream requirement;
    requirement << "in [" << lower << ", " << upper << "]";
    ThrowInvalidOption(option, requirement.str(), value);
  }
}

}  // namespace colmapx
