// SPDX-License-Identifier: Apache-2.0
// number_text.hpp — the one grammar of the programs' real-valued options (cabsusp-plant,
// cabsusp-hil, cabsusp-ecu, cabsusp-replay): what a user types, not what strtod takes.
#ifndef CABSUSP_PLANT_NUMBER_TEXT_HPP
#define CABSUSP_PLANT_NUMBER_TEXT_HPP

#include <string>

namespace cabsusp::plant {

// A plain decimal into x: digits, then optionally '.' and digits (and a leading '-' if
// allow_minus, an exponent 'e', an optional '-' and digits if allow_exponent: tolerances,
// 1e-8); false for what strtod alone would also take (a blank, '+', hex, another
// exponent, inf/nan, ".5", "5.").
bool plain_decimal(const std::string& v, double& x, bool allow_minus = false,
                   bool allow_exponent = false);

}  // namespace cabsusp::plant

#endif  // CABSUSP_PLANT_NUMBER_TEXT_HPP
