// SPDX-License-Identifier: Apache-2.0
// number_text.cpp — see number_text.hpp.
#include "cabsusp/plant/number_text.hpp"

#include <cmath>
#include <cstdlib>

namespace cabsusp::plant {

bool plain_decimal(const std::string& v, double& x, bool allow_minus, bool allow_exponent) {
  if (allow_minus && !v.empty() && v[0] == '-') {
    if (!plain_decimal(v.substr(1), x, false, allow_exponent)) return false;
    x = -x;
    return true;
  }
  const std::size_t e = allow_exponent ? v.find('e') : std::string::npos;
  const std::string mantissa = v.substr(0, e);
  const std::size_t dot = mantissa.find('.');
  const std::string whole = mantissa.substr(0, dot);
  const std::string frac = dot == std::string::npos ? "" : mantissa.substr(dot + 1);
  const auto digits = [](const std::string& t) {
    return t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (whole.empty() || !digits(whole) || !digits(frac) || (dot != std::string::npos && frac.empty())) {
    return false;
  }
  if (e != std::string::npos) {
    const std::string ex = v.substr(e + 1);
    const std::string ex_digits = !ex.empty() && ex[0] == '-' ? ex.substr(1) : ex;
    if (ex_digits.empty() || !digits(ex_digits)) return false;
  }
  x = std::strtod(v.c_str(), nullptr);
  return std::isfinite(x);
}

}  // namespace cabsusp::plant
