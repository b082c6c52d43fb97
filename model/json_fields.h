// Reading the fields of a JSON config (the weights sidecar's) into C++ values. nlohmann converts a
// floating-point number to int with a cast, undefined beyond int's range (found by fuzzing the sidecar), and
// an integer beyond it by truncation: an int field here takes only an integer that fits.
#pragma once

#include <array>
#include <limits>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace colmapx {

inline void ReadJsonField(const nlohmann::json& value, int* field) {
  if (!value.is_number_integer() || value.get<long long>() < std::numeric_limits<int>::min() ||
      (value.is_number_unsigned() ? value.get<unsigned long long>() > std::numeric_limits<int>::max()
                                  : value.get<long long>() > std::numeric_limits<int>::max())) {
    throw std::invalid_argument("expected an integer of at most " + std::to_string(std::numeric_limits<int>::max()) +
                                ", not " + value.dump());
  }
  *field = value.get<int>();
}

template <size_t N>
void ReadJsonField(const nlohmann::json& value, std::array<int, N>* field) {
  if (!value.is_array() || value.size() != N) {
    throw std::invalid_argument("expected an array of " + std::to_string(N) + " integers, not " + value.dump());
  }
  for (size_t k = 0; k < N; ++k) ReadJsonField(value[k], &(*field)[k]);
}

// Strings, doubles: nlohmann's own conversion, which throws nlohmann::json::type_error for another type.
template <typename T>
void ReadJsonField(const nlohmann::json& value, T* field) {
  value.get_to(*field);
}

}  // namespace colmapx
