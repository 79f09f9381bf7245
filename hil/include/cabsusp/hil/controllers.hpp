// SPDX-License-Identifier: Apache-2.0
// controllers.hpp — the controller configurations of a HIL run: names and ECU modes.
#ifndef CABSUSP_HIL_CONTROLLERS_HPP
#define CABSUSP_HIL_CONTROLLERS_HPP

#include <cstdint>
#include <optional>
#include <string>

namespace cabsusp::hil {

// The controller configurations of a run (docs/design.md §8). stock: passive plant, ECU mode off.
enum class Controller { stock, off, on, sa, nj, hsac };
std::optional<Controller> controller_from_name(const std::string& name);
const char* controller_name(Controller c);
// The firmware mode (cs_mode_t value) the ECU is configured with for c.
std::uint8_t controller_mode(Controller c);

}  // namespace cabsusp::hil

#endif
