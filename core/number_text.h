#pragma once
// Numbers as text for error messages and reports, one spelling across the project.
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>

namespace handforge {

// As an ostream prints it: 0.4, 240.99, 1e-06.
inline std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Fixed decimals: fixed_text(3.14159, 2) == "3.14".
inline std::string fixed_text(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// "12.5%" (one decimal), "-" when there is no whole.
inline std::string percent_text(uint64_t part, uint64_t whole) {
  return whole == 0 ? std::string("-")
                    : fixed_text(100.0 * static_cast<double>(part) / static_cast<double>(whole), 1) + "%";
}

}  // namespace handforge
