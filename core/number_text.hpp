// Numbers as text in the output files: the shortest decimal that reads back as the same double
// (std::to_chars without a precision), so a file holds every bit of a figure in as few
// characters as that takes: 0.1 is "0.1", not "0.10000000000000001" (%.17g) or a rounded
// "0.1000000001" (%.10g, which loses bits). NaN and infinities are "nan", "-nan", "inf", "-inf",
// as printf writes them.
#pragma once

#include <charconv>
#include <string>

namespace zerog {

// Longest shortest form of a double: sign, 17 digits, point, exponent "e-308".
inline constexpr int kNumberTextMax = 32;

// Writes v at `first` and returns the end (at most kNumberTextMax characters).
inline char* NumberText(char* first, double v) {
  return std::to_chars(first, first + kNumberTextMax, v).ptr;
}

inline void AppendNumberText(std::string& out, double v) {
  char buf[kNumberTextMax];
  out.append(buf, NumberText(buf, v));
}

inline std::string NumberText(double v) {
  std::string s;
  AppendNumberText(s, v);
  return s;
}

}  // namespace zerog
