// SPDX-License-Identifier: Apache-2.0
// controllers.cpp — the controller configurations' names and ECU modes (controllers.hpp).
#include "cabsusp/hil/controllers.hpp"

#include <cstddef>
#include <string_view>

#include "cs_modes.h"
#include "cs_types.h"  // cs_mode_t

namespace cabsusp::hil {
namespace {

// The modes' names, indexed by wire value (cs_modes.h, from the DBC).
#define CS_X_NAME(value, enumerator, suffix, name) name,
constexpr const char* kModeNames[] = {CS_MODE_LIST(CS_X_NAME)};
#undef CS_X_NAME
constexpr std::size_t kModes = sizeof kModeNames / sizeof kModeNames[0];

// Controller's mode enumerators are the modes, in value order, with their names: a mode
// renamed or moved in the DBC stops the build here, and so does one added to it until
// Controller has an enumerator for it (give it its check below too).
static_assert(kModes == CS_NUM_MODES);
static_assert(static_cast<std::size_t>(Controller::stock) == kModes,
              "Controller: one enumerator per mode of cs_modes.h, then stock");
static_assert(static_cast<std::uint8_t>(Controller::off) == CS_MODE_OFF &&
              std::string_view(kModeNames[CS_MODE_OFF]) == "off");
static_assert(static_cast<std::uint8_t>(Controller::on) == CS_MODE_ON &&
              std::string_view(kModeNames[CS_MODE_ON]) == "on");
static_assert(static_cast<std::uint8_t>(Controller::sa) == CS_MODE_SA &&
              std::string_view(kModeNames[CS_MODE_SA]) == "sa");
static_assert(static_cast<std::uint8_t>(Controller::nj) == CS_MODE_NJ &&
              std::string_view(kModeNames[CS_MODE_NJ]) == "nj");
static_assert(static_cast<std::uint8_t>(Controller::hsac) == CS_MODE_HSAC &&
              std::string_view(kModeNames[CS_MODE_HSAC]) == "hsac");

}  // namespace

std::optional<Controller> controller_from_name(const std::string& name) {
  if (name == "stock") return Controller::stock;
  for (std::size_t v = 0; v < kModes; ++v) {
    if (name == kModeNames[v]) return static_cast<Controller>(v);
  }
  return std::nullopt;
}

const char* controller_name(Controller c) {
  const auto v = static_cast<std::size_t>(c);
  return (v < kModes) ? kModeNames[v] : "stock";
}

std::uint8_t controller_mode(Controller c) {
  return (c == Controller::stock) ? static_cast<std::uint8_t>(CS_MODE_OFF)
                                  : static_cast<std::uint8_t>(c);
}

}  // namespace cabsusp::hil
