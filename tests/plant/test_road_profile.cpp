// test_road_profile.cpp — plant/src/road.cpp: ISO 8608 class values, the generator's PSD
// (exact from its own line amplitudes, and measured on the tabulated profile per octave
// band), left/right coherence, seeding, bumps, crown and the speed profile.
#include <complex>
#include <vector>

#include "cabsusp/plant/road.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

static void iso8608_class_values(void** state) {
  (void)state;
  // ISO 8608 Table: geometric means of Gd(n0), 1e-6 m^3.
  const double want[8] = {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
  for (int c = 0; c < 8; ++c) {
    ASSERT_REL(cp::iso8608_gd_n0_m3(static_cast<char>('A' + c)), want[c] * 1e-6, 1e-15);
  }
  ASSERT_REL(cp::iso8608_psd_m3('C', 0.1), 256e-6, 1e-15);
  ASSERT_REL(cp::iso8608_psd_m3('C', 1.0), 256e-6 / 100.0, 1e-15);  // w = 2
  ASSERT_REL(cp::iso8608_psd_m3('A', 0.05), 64e-6, 1e-15);
}

static void generator_lines_carry_the_class_psd(void** state) {
  (void)state;
  cp::IsoRoad r;
  r.road_class = 'C';
  const cp::IsoLines l = cp::iso8608_lines(r);
  assert_true(l.n_cycles_per_m.size() == 1491);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < l.amp_m.size(); ++k) {
    const double psd = l.amp_m[k] * l.amp_m[k] / (2.0 * l.dn);
    worst = std::max(worst, std::fabs(psd / cp::iso8608_psd_m3('C', l.n_cycles_per_m[k]) - 1.0));
  }
  print_message("line PSD amp^2/(2 dn) vs Gd(n): worst relative error %.3g\n", worst);
  assert_true(worst < 1e-12);
}

// The tabulated profile (what the tractor sees), sampled on its grid over one period of the
// line grid (1/dn = 500 m): the power in each octave band from the DFT equals the band
// integral of Gd(n) (within 2 %: the only loss is the taper at the start, excluded here by
// sampling past it, and rounding), the total variance equals sum amp^2/2.
static void tabulated_profile_psd_per_octave_band(void** state) {
  (void)state;
  cp::IsoRoad r;
  r.road_class = 'D';
  r.seed = 42;
  r.from_m = 0.0;
  r.taper_m = 10.0;
  const double s_start = 20.0, period = 1.0 / r.resolution_cycles_per_m;
  const cp::RoadProfile prof({r}, {}, cp::Crown{}, s_start - 1.0, s_start + period + 1.0);
  const double ds = cp::RoadProfile::kGrid_m;
  const long n = static_cast<long>(std::llround(period / ds));
  std::vector<double> zl(static_cast<std::size_t>(n)), zr(static_cast<std::size_t>(n));
  double var = 0.0, cross = 0.0, var_r = 0.0, sl2 = 0.0, sr2 = 0.0, slr = 0.0;
  for (long j = 0; j < n; ++j) {
    const Eigen::Vector2d z = prof.height_m(s_start + static_cast<double>(j) * ds);
    zl[static_cast<std::size_t>(j)] = z[0];
    zr[static_cast<std::size_t>(j)] = z[1];
    // Slopes (what the wheels' velocities follow): a flat spectrum, ~1500 lines of equal
    // weight, so independent tracks show |correlation| ~ 1/sqrt(1500).
    const Eigen::Vector2d g = prof.slope(s_start + static_cast<double>(j) * ds);
    sl2 += g[0] * g[0];
    sr2 += g[1] * g[1];
    slr += g[0] * g[1];
  }
  double mean = 0.0, mean_r = 0.0;
  for (long j = 0; j < n; ++j) {
    mean += zl[static_cast<std::size_t>(j)] / static_cast<double>(n);
    mean_r += zr[static_cast<std::size_t>(j)] / static_cast<double>(n);
  }
  for (long j = 0; j < n; ++j) {
    const double a = zl[static_cast<std::size_t>(j)] - mean, b = zr[static_cast<std::size_t>(j)] - mean_r;
    var += a * a / static_cast<double>(n);
    var_r += b * b / static_cast<double>(n);
    cross += a * b / static_cast<double>(n);
  }
  const cp::IsoLines l = cp::iso8608_lines(r);
  const double var_want = 0.5 * l.amp_m.squaredNorm();
  const double slope_corr = slr / std::sqrt(sl2 * sr2);
  print_message("variance %.6g m^2 (L), %.6g (R), lines %.6g; L/R correlation %.3f, of slopes %.3f\n",
                var, var_r, var_want, cross / std::sqrt(var * var_r), slope_corr);
  ASSERT_REL(var, var_want, 0.01);
  ASSERT_REL(var_r, var_want, 0.01);
  assert_true(std::fabs(slope_corr) < 0.1);  // independent tracks
  // Octave bands [n, 2n) from 0.02 cycles/m: DFT power of the lines in the band.
  for (double lo = 0.02; lo * 2.0 <= 3.0 + 1e-9; lo *= 2.0) {
    double got = 0.0, want = 0.0;
    for (Eigen::Index k = 0; k < l.n_cycles_per_m.size(); ++k) {
      const double nk = l.n_cycles_per_m[k];
      if (nk < lo - 1e-12 || nk >= 2.0 * lo - 1e-12) continue;
      std::complex<double> acc = 0.0, ph = 1.0;
      const std::complex<double> rot = std::exp(std::complex<double>(0.0, -2.0 * M_PI * nk * ds));
      for (long j = 0; j < n; ++j) {
        acc += zl[static_cast<std::size_t>(j)] * ph;
        ph *= rot;
      }
      const double amp = 2.0 * std::abs(acc) / static_cast<double>(n);
      got += 0.5 * amp * amp;
      want += cp::iso8608_psd_m3('D', nk) * l.dn;  // integral of Gd over the line's cell
    }
    print_message("octave [%.3f, %.3f) cycles/m: power %.4g m^2, Gd integral %.4g m^2 (%.2f %%)\n",
                  lo, 2 * lo, got, want, 100.0 * (got / want - 1.0));
    ASSERT_REL(got, want, 0.02);
  }
}

static void identical_tracks_seed_and_shapes(void** state) {
  (void)state;
  cp::IsoRoad r;
  r.road_class = 'B';
  r.identical_tracks = true;
  const cp::RoadProfile same({r}, {}, cp::Crown{}, -10.0, 200.0);
  const cp::RoadProfile again({r}, {}, cp::Crown{}, -10.0, 200.0);
  r.seed = 2;
  const cp::RoadProfile other({r}, {}, cp::Crown{}, -10.0, 200.0);
  bool differs = false;
  for (double s : {0.0, 5.0, 12.345, 77.7, 150.0}) {
    const Eigen::Vector2d z = same.height_m(s);
    assert_true(z[0] == z[1]);
    assert_true(z == again.height_m(s));
    differs = differs || other.height_m(s)[0] != z[0];
    // The slope is the derivative of the height (central difference).
    const double h = 1e-5;
    const double fd = (same.height_m(s + h)[0] - same.height_m(s - h)[0]) / (2 * h);
    ASSERT_NEAR(same.slope(s)[0], fd, 1e-6);
  }
  assert_true(differs);
  ASSERT_NEAR(same.height_m(0.0)[0], 0.0, 0.0);  // tapered in from from_m
  // Bump: half cosine on the chosen track only.
  cp::RoadBump b;
  b.at_m = 10.0;
  b.length_m = 2.0;
  b.height_m = 0.05;
  b.right = false;
  const cp::RoadProfile bump({}, {b}, cp::Crown{}, -10.0, 50.0);
  ASSERT_NEAR(bump.height_m(11.0)[0], 0.05, 1e-15);
  ASSERT_NEAR(bump.height_m(11.0)[1], 0.0, 0.0);
  ASSERT_NEAR(bump.height_m(10.5)[0], 0.025, 1e-15);
  ASSERT_NEAR(bump.slope(10.5)[0], 0.05 * M_PI / 2.0, 1e-14);
  // Crown: + slope = left higher, reached over the ramp.
  cp::Crown c;
  c.cross_slope = 0.02;
  c.start_m = 5.0;
  c.ramp_m = 10.0;
  const cp::RoadProfile crown({}, {}, c, -10.0, 50.0);
  ASSERT_NEAR(crown.crown_height_m(30.0, 1.0), 0.02, 1e-15);
  ASSERT_NEAR(crown.crown_height_m(30.0, -1.0), -0.02, 1e-15);
  ASSERT_NEAR(crown.crown_height_m(10.0, 1.0), 0.01, 1e-15);
  ASSERT_NEAR(crown.crown_height_m(4.0, 1.0), 0.0, 0.0);
}

static void speed_profile_closed_form(void** state) {
  (void)state;
  const cp::SpeedProfile sp(20.0, {{2.0, 4.0, 10.0}, {8.0, 2.0, 0.0}});
  ASSERT_NEAR(sp.speed_mps(1.0), 20.0, 0.0);
  ASSERT_NEAR(sp.speed_mps(4.0), 15.0, 1e-12);
  ASSERT_NEAR(sp.speed_mps(7.0), 10.0, 0.0);
  ASSERT_NEAR(sp.speed_mps(11.0), 0.0, 0.0);
  ASSERT_NEAR(sp.accel_mps2(4.0), -10.0 * M_PI / 8.0, 1e-12);  // peak of the half sine
  // distance = integral of speed (trapezoid rule, fine steps), and exact end values.
  double s = 0.0;
  const double h = 1e-4;
  for (double t = 0.0; t < 12.0 - 1e-12; t += h) s += 0.5 * h * (sp.speed_mps(t) + sp.speed_mps(t + h));
  ASSERT_NEAR(sp.distance_m(12.0), s, 1e-6);
  ASSERT_NEAR(sp.distance_m(12.0), 2.0 * 20.0 + 4.0 * 15.0 + 2.0 * 10.0 + 2.0 * 5.0, 1e-9);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(iso8608_class_values),
      cmocka_unit_test(generator_lines_carry_the_class_psd),
      cmocka_unit_test(tabulated_profile_psd_per_octave_band),
      cmocka_unit_test(identical_tracks_seed_and_shapes),
      cmocka_unit_test(speed_profile_closed_form),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
