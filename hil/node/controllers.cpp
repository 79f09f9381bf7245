// SPDX-License-Identifier: Apache-2.0
// controllers.cpp — the controller configurations' names and ECU modes (controllers.hpp).
#include "cabsusp/hil/controllers.hpp"

#include "cs_types.h"  // cs_mode_t

namespace cabsusp::hil {

std::optional<Controller> controller_from_name(const std::string& name) {
  for (Controller c : {Controller::stock, Controller::off, Controller::on, Controller::sa,
                       Controller::nj, Controller::hsac}) {
    if (name == controller_name(c)) return c;
  }
  return std::nullopt;
}

const char* controller_name(Controller c) {
  switch (c) {
    case Controller::stock: return "stock";
    case Controller::off: return "off";
    case Controller::on: return "on";
    case Controller::sa: return "sa";
    case Controller::nj: return "nj";
    case Controller::hsac: return "hsac";
  }
  return "?";
}

std::uint8_t controller_mode(Controller c) {
  switch (c) {
    case Controller::stock:
    case Controller::off: return CS_MODE_OFF;
    case Controller::on: return CS_MODE_ON;
    case Controller::sa: return CS_MODE_SA;
    case Controller::nj: return CS_MODE_NJ;
    case Controller::hsac: return CS_MODE_HSAC;
  }
  return CS_MODE_OFF;
}

}  // namespace cabsusp::hil
