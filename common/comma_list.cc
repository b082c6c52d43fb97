#include "common/comma_list.h"

#include <sstream>
#include <stdexcept>

namespace colmapx {

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> fields;
  std::stringstream stream(text);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  return fields;
}

std::vector<double> ParseCommaSeparatedNumbers(const std::string& option, const std::string& text) {
  std::vector<double> numbers;
  for (const std::string& field : SplitCommas(text)) {
    size_t parsed = 0;
    double number = 0;
    try {
      number = std::stod(field, &parsed);
    } catch (const std::exception&) {
      parsed = 0;
    }
    if (parsed == 0 || parsed != field.size()) {
      throw std::invalid_argument("--" + option + ": '" + field + "' is not a number");
    }
    numbers.push_back(number);
  }
  return numbers;
}

}  // namespace colmapx
