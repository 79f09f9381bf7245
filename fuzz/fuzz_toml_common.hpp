// SPDX-License-Identifier: Apache-2.0
// fuzz_toml_common.hpp — the TOML loader targets' shared part: the input goes to a temp
// file (one per process, rewritten each run), the loader reads it; InputError is the only
// allowed failure. Any other exception, or a crash, is a finding (abort).
#ifndef CABSUSP_FUZZ_TOML_COMMON_HPP
#define CABSUSP_FUZZ_TOML_COMMON_HPP

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <unistd.h>

#include "cabsusp/plant/errors.hpp"

namespace fuzz {

inline void check(bool ok) {
  if (!ok) std::abort();
}

// lo <= x <= hi, finite; strict: x > 0 as well (Sign::positive).
inline void in_range(double x, double lo, double hi, bool strict = false) {
  check(std::isfinite(x) && x >= lo && x <= hi);
  if (strict) check(x > 0.0);
}

inline const std::string& temp_path() {
  static std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    std::string tmpl = std::string(dir != nullptr && dir[0] != '\0' ? dir : "/tmp") +
                       "/cabsusp-fuzz-XXXXXX.toml";
    int fd = mkstemps(tmpl.data(), 5);
    check(fd >= 0);
    close(fd);
    std::atexit([] { std::remove(temp_path().c_str()); });
    return tmpl;
  }();
  return path;
}

inline void write_input(const std::uint8_t* data, std::size_t size) {
  std::FILE* fp = std::fopen(temp_path().c_str(), "wb");
  check(fp != nullptr);
  check(size == 0 || std::fwrite(data, 1, size, fp) == size);
  check(std::fclose(fp) == 0);
}

// Run load(path); validate(result) on success. InputError: fine. Anything else: abort.
template <class Load, class Validate>
void run(const std::uint8_t* data, std::size_t size, Load load, Validate validate) {
  write_input(data, size);
  try {
    validate(load(temp_path()));
  } catch (const cabsusp::plant::InputError& e) {
    check(e.what() != nullptr && e.what()[0] != '\0');
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: exception other than InputError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: non-standard exception\n");
    std::abort();
  }
}

}  // namespace fuzz

#endif
