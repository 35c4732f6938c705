// Value types a spec may use besides numbers, integers, booleans, strings, arrays and vectors
// (core/settings.hpp): what sweep files need. The archives of sim/scene/yaml_archive.hpp and
// sim/scene/key_reference.hpp know them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace zerog {

// Any YAML value, kept as its flow text (`0.1`, `[0.0, 2.5, 3.8]`, `"abc"` as written): what a
// sweep axis passes on to `--set` unchanged.
struct YamlText {
  std::string text;
};

// A number or a list of numbers; `list` says which was written (`0.1` or `[0.1]`).
struct NumberOrList {
  std::vector<double> values;
  bool list{false};
};

// A non-negative integer that may also be written as a number with an integer value (`3.0`,
// `1e3`): digits are read exactly (up to 2^64 - 1), other spellings up to 2^53, the largest
// integer a double holds exactly.
struct WholeNumber {
  std::uint64_t value{0};
};

// Values made of real numbers: the ones bounded by their key's physical magnitude
// (PhysicalMagnitude in sim/scene/key_reference.hpp). Integers (seeds, counts) are not.
template <class T>
struct IsReal : std::false_type {};
template <>
struct IsReal<double> : std::true_type {};
template <std::size_t N>
struct IsReal<std::array<double, N>> : std::true_type {};
template <>
struct IsReal<std::vector<double>> : std::true_type {};
template <>
struct IsReal<NumberOrList> : std::true_type {};
template <class T>
struct IsReal<std::optional<T>> : IsReal<T> {};

}  // namespace zerog
