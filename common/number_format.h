// Numbers as the reports and pictures print them.
#pragma once

#include <iomanip>
#include <sstream>
#include <string>

namespace colmapx {

// `value` with exactly `digits` decimals ("0.9592").
inline std::string FixedDecimals(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

}  // namespace colmapx
