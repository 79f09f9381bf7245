// SPDX-License-Identifier: Apache-2.0
// plant_test.hpp — shared bits of the plant tests (cmocka from C++).
#ifndef CABSUSP_TESTS_PLANT_TEST_HPP
#define CABSUSP_TESTS_PLANT_TEST_HPP

// Include this header last: cmocka defines a fail() macro that clashes with
// std::basic_ios::fail, so every C++ header must come before it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/params.hpp"
#include "cabsusp/plant/scenario.hpp"
#include "cabsusp/plant/scenario_inputs.hpp"

// clang-format off
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
extern "C" {  // cmocka 1.1 declares its functions without C linkage for C++
#include <cmocka.h>
}
// clang-format on

namespace plant_test {

inline cabsusp::plant::Params params(const std::string& name) {
  return cabsusp::plant::load_params(cabsusp::plant::resolve_data_file(name, "params"));
}

inline cabsusp::plant::Scenario still(double duration_s, bool leveling) {
  cabsusp::plant::Scenario s;
  s.name = "test";
  s.duration_s = duration_s;
  s.kind = cabsusp::plant::Scenario::Kind::none;
  s.leveling = leveling;
  return s;
}

// Files for the loader tests: the text of a file, and scratch copies in a per-process
// temporary folder (tag names the test program).
inline std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::filesystem::path temp_dir(const std::string& tag) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

inline std::string write_temp(const std::string& tag, const std::string& name,
                              const std::string& text) {
  const std::filesystem::path p = temp_dir(tag) / name;
  std::ofstream(p) << text;
  return p.string();
}

// s with the first from replaced by to; from must be there.
inline std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  assert_true(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

// load(path) must throw InputError naming "path:key" and saying what.
template <typename Load>
void expect_error(Load load, const std::string& path, const std::string& key, const char* what) {
  try {
    load(path);
  } catch (const cabsusp::plant::InputError& e) {
    const std::string msg = e.what();
    print_message("  %s\n", msg.c_str());
    assert_true(msg.find(path + ":" + key) != std::string::npos);
    assert_true(msg.find(what) != std::string::npos);
    return;
  }
  print_error("no error for %s (%s)\n", path.c_str(), key.c_str());
  fail();
}

// |got - want| <= tol, with both values printed on failure.
#define ASSERT_NEAR(got, want, tol)                                                        \
  do {                                                                                     \
    const double g_ = (got), w_ = (want), t_ = (tol);                                      \
    if (!(std::fabs(g_ - w_) <= t_)) {                                                     \
      print_error("%s = %.12g, expected %.12g within %.3g (%s:%d)\n", #got, g_, w_, t_,   \
                  __FILE__, __LINE__);                                                     \
      fail();                                                                              \
    }                                                                                      \
  } while (0)

// Relative: |got - want| <= rel * |want|.
#define ASSERT_REL(got, want, rel) ASSERT_NEAR((got), (want), (rel) * std::fabs(want))

}  // namespace plant_test

#endif
