// SPDX-License-Identifier: Apache-2.0
// test_trace_format.cpp — plant/src/trace.cpp format_g9 and format_fixed: the CSV text of a
// real column is the C library's printf "%.9g" / "%.Nf" (the reference here), bit for bit,
// over every binary exponent the fast paths take and beyond, around rounding half-way
// points, powers of ten and the carry into the next power of ten.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "cabsusp/plant/trace.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

static long g_failures = 0;

static void check(double v) {
  char ref[64];
  std::snprintf(ref, sizeof ref, "%.9g", v);
  char got[64];
  char* const end = cp::format_g9(got, got + sizeof got, v);
  assert_non_null(end);
  const std::string text(got, static_cast<std::size_t>(end - got));
  if (text != ref && g_failures++ < 10) std::fprintf(stderr, "%.17g: got %s, printf %s\n", v, text.c_str(), ref);
}

static void random_doubles_over_the_exponents(void** state) {
  (void)state;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> mant(1.0, 2.0);
  g_failures = 0;
  for (int e = -80; e <= 80; ++e) {
    for (int k = 0; k < 4000; ++k) {
      const double v = std::ldexp(mant(rng), e);
      check(v);
      check(-v);
    }
  }
  // Any bit pattern (subnormals, huge, the fallback's range).
  for (int k = 0; k < 200000; ++k) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) check(v);
  }
  assert_int_equal(g_failures, 0);
}

static void halfway_points_powers_of_ten_and_carries(void** state) {
  (void)state;
  g_failures = 0;
  for (int x = -25; x <= 25; ++x) {
    const double p = std::pow(10.0, x);
    for (double m : {1.0, 1.5, 9.999999995, 9.9999999949, 9.9999999951, 1.000000005, 1.0000000015,
                     1.0000000025, 2.5, 1.23456789, 1.234567885, 1.234567895, 9.99999999, 5.0}) {
      const double v = m * p;
      check(v);
      check(std::nextafter(v, 0.0));
      check(std::nextafter(v, 1e300));
      check(-v);
    }
  }
  // Values with nine digits and a decimal half after them, exactly as doubles can hold.
  for (long d = 100000000; d < 100000000 + 20000; ++d) {
    check(static_cast<double>(d) + 0.5);
    check((static_cast<double>(d) + 0.5) / 1024.0);
  }
  for (double v : {0.0, -0.0, 1.0, -1.0, 123456789.0, 1234567890.0, 0.0001, 0.00001, 1e-5, 99999999.95,
                   999999999.5, 1e9, 1e16, 1e17, 1e18, 5e-324, 1.7976931348623157e308}) {
    check(v);
  }
  assert_int_equal(g_failures, 0);
}

static void check_fixed(double v, int decimals) {
  char ref[400];
  std::snprintf(ref, sizeof ref, "%.*f", decimals, v);
  char got[400];
  char* const end = cp::format_fixed(got, got + sizeof got, v, decimals);
  assert_non_null(end);
  const std::string text(got, static_cast<std::size_t>(end - got));
  if (text != ref && g_failures++ < 10) {
    std::fprintf(stderr, "%.17g %%.%df: got %s, printf %s\n", v, decimals, text.c_str(), ref);
  }
}

static void fixed_decimals_as_printf(void** state) {
  (void)state;
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> mant(1.0, 2.0);
  g_failures = 0;
  for (int decimals = 0; decimals <= 9; ++decimals) {
    for (int e = -40; e <= 60; ++e) {
      for (int k = 0; k < 400; ++k) {
        const double v = std::ldexp(mant(rng), e);
        check_fixed(v, decimals);
        check_fixed(-v, decimals);
      }
    }
    // Half-way points in decimal and in binary, and values that round to zero.
    for (long m = -3000; m <= 3000; ++m) {
      check_fixed((static_cast<double>(m) + 0.5) * std::pow(10.0, -decimals), decimals);
      check_fixed(static_cast<double>(m) / 1024.0, decimals);
      check_fixed(static_cast<double>(m) * 1e-3, decimals);
    }
    for (double v : {0.0, -0.0, -0.04, 0.5, 1.5, 2.5, -2.5, 999999999.5, 1e15, 1e300}) check_fixed(v, decimals);
  }
  check_fixed(1.5, 12);  // beyond 9 decimals: std::to_chars, still printf's text
  assert_int_equal(g_failures, 0);
}

static void too_small_a_buffer_is_refused(void** state) {
  (void)state;
  char b[4];
  assert_null(cp::format_g9(b, b + sizeof b, 1.23456789));
  assert_non_null(cp::format_g9(b, b + sizeof b, 1.0));  // "1" fits
  assert_null(cp::format_fixed(b, b + sizeof b, 12.345, 3));
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(random_doubles_over_the_exponents),
      cmocka_unit_test(halfway_points_powers_of_ten_and_carries),
      cmocka_unit_test(fixed_decimals_as_printf),
      cmocka_unit_test(too_small_a_buffer_is_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
