// SPDX-License-Identifier: Apache-2.0
// errors.hpp — the two ways the plant can fail.
//
// InputError: a parameter or scenario file (or a command-line value) is wrong. The message
//             names the file and the key: "FILE:KEY: what". Programs exit 2 on it.
// RunError:   the simulation itself failed (a CVODE flag, a non-finite state). The message
//             names the call, the flag and the simulated time. Programs exit 1 on it.
#ifndef CABSUSP_PLANT_ERRORS_HPP
#define CABSUSP_PLANT_ERRORS_HPP

#include <stdexcept>
#include <string>

namespace cabsusp::plant {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A negative CVODE return flag (or a failure detected around a CVODE call).
class CvodeError : public RunError {
 public:
  CvodeError(std::string call, int flag, double t_s, const std::string& detail);
  const std::string& call() const noexcept { return call_; }
  int flag() const noexcept { return flag_; }
  double t_s() const noexcept { return t_s_; }

 private:
  std::string call_;
  int flag_;
  double t_s_;
};

}  // namespace cabsusp::plant

#endif
