// SPDX-License-Identifier: Apache-2.0
// test_road_profile.cpp — plant/src/road.cpp: ISO 8608 class values, the isotropic
// left/right correlation against the integral of the isotropic 2-D spectrum, the generator's
// lines (Gd exactly, the transform length, rho per line), the tabulated profile (the sum of
// its lines at the nodes, power per octave band, no repeat within the road), bit-identical
// profiles from the same scenario file, seeding, bumps, crown and the speed profile.
// The measured coherence of long tracks is tests/plant/test_road_coherence.py.
#include <complex>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "cabsusp/plant/road.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

namespace {

constexpr double kH = cp::RoadProfile::kGrid_m;

// The isotropic model, evaluated from its definition rather than from the closed form: with
// the 2-D spectrum G2(k) ~ k^-(w+1) = k^-3 (w = 2), a track's PSD is the integral over the
// lateral wavenumber m of G2(sqrt(n^2 + m^2)) and the cross-PSD of two tracks B apart the same
// with cos(2 pi m B), so rho = int cos(2 pi m B) (n^2+m^2)^-3/2 dm / int (n^2+m^2)^-3/2 dm.
// With m = n sinh(u) the denominator is 2/n^2 and rho = int_0^inf cos(x sinh u)/cosh^2 u du,
// x = 2 pi n B. Integrated by Simpson between the zeros of the cosine (u_j = asinh((j + 1/2)
// pi / x)): the terms alternate and fall as j^-3, so the mean of the last two partial sums
// leaves ~1e-11; Simpson on 64 panels per half wave (1024 on the first) ~1e-8.
double rho_by_integral(double n, double b) {
  const double x = 2.0 * M_PI * n * b;
  const auto f = [x](double u) { return std::cos(x * std::sinh(u)) / (std::cosh(u) * std::cosh(u)); };
  double sum = 0.0, prev = 0.0, a = 0.0;
  for (int j = 0; j <= 2000; ++j) {
    const double e = std::asinh((j + 0.5) * M_PI / x);
    const int m = j == 0 ? 1024 : 64;
    const double h = (e - a) / m;
    double s = f(a) + f(e);
    for (int i = 1; i < m; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
    prev = sum;
    sum += s * h / 3.0;
    a = e;
  }
  return 0.5 * (sum + prev);
}

// Smallest power of two >= v (the transform length the generator's contract names).
long pow2_at_least(double v) {
  long p = 1;
  while (static_cast<double>(p) < v) p *= 2;
  return p;
}

// Integral of Gd over [a, b]: Gd(n0) n0^2 (1/a - 1/b) for w = 2.
double gd_integral(char c, double a, double b) {
  return cp::iso8608_gd_n0_m3(c) * cp::kIso8608N0CyclesPerM * cp::kIso8608N0CyclesPerM * (1.0 / a - 1.0 / b);
}

cp::IsoRoad iso(char c, std::uint64_t seed, cp::IsoRoad::Tracks tracks, double road_end_m) {
  cp::IsoRoad r;
  r.road_class = c;
  r.seed = seed;
  r.tracks = tracks;
  r.track_width_m = tracks == cp::IsoRoad::Tracks::isotropic ? 1.9 : 0.0;
  r.road_end_m = road_end_m;
  return r;
}

}  // namespace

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

// The closed form x K1(x) against the integral of the isotropic spectrum, from long waves
// (rho -> 1) to where it has died out, for the shipped 1.9 m and the validated 0.5 / 4 m.
static void isotropic_correlation_is_the_2d_spectrum_integral(void** state) {
  (void)state;
  double worst = 0.0;
  for (double b : {0.5, 1.9, 4.0}) {
    for (double n : {0.001, 0.005, 0.02, 0.05, 0.0838, 0.1, 0.2, 0.5, 1.0, 3.0}) {
      const double got = cp::isotropic_track_correlation(n, b), want = rho_by_integral(n, b);
      worst = std::max(worst, std::fabs(got - want));
      ASSERT_NEAR(got, want, 1e-7);
    }
  }
  print_message("rho = x K1(x) vs the 2-D spectrum integral: worst |difference| %.2g\n", worst);
  ASSERT_NEAR(cp::isotropic_track_correlation(0.0, 1.9), 1.0, 0.0);
  // 2 pi n B = 1: K1(1) = 0.6019072302 (Abramowitz & Stegun Table 9.8).
  ASSERT_NEAR(cp::isotropic_track_correlation(1.0 / (2.0 * M_PI * 1.9), 1.9), 0.6019072302, 1e-9);
}

static void generator_lines_carry_the_class_psd(void** state) {
  (void)state;
  // 1000 m from s = 0: 40001 nodes, so a 65536-point transform (1638.4 m period).
  cp::IsoRoad r = iso('C', 3, cp::IsoRoad::Tracks::isotropic, 1000.0);
  const cp::IsoLines l = cp::iso8608_lines(r);
  const long nfft = pow2_at_least(1000.0 / kH + 1.0);
  assert_true(l.nfft == nfft && nfft == 65536);
  ASSERT_REL(l.dn, 1.0 / (static_cast<double>(nfft) * kH), 1e-15);
  assert_true(1.0 / l.dn >= 1000.0);  // one period covers the road: no repeat on it
  const auto k0 = static_cast<long>(std::ceil(0.02 / l.dn)), k1 = static_cast<long>(std::floor(3.0 / l.dn));
  assert_true(l.n_cycles_per_m.size() == k1 - k0 + 1 && l.first_bin == k0);
  double worst = 0.0, worst_rho = 0.0;
  for (Eigen::Index k = 0; k < l.amp_m.size(); ++k) {
    ASSERT_REL(l.n_cycles_per_m[k], static_cast<double>(k0 + k) * l.dn, 1e-14);
    const double psd = l.amp_m[k] * l.amp_m[k] / (2.0 * l.dn);
    worst = std::max(worst, std::fabs(psd / cp::iso8608_psd_m3('C', l.n_cycles_per_m[k]) - 1.0));
    if (k < 20 || k % 97 == 0) {
      const double d = std::fabs(l.rho[k] - rho_by_integral(l.n_cycles_per_m[k], 1.9));
      worst_rho = std::max(worst_rho, d);
      ASSERT_NEAR(d, 0.0, 1e-7);
    }
  }
  print_message("%ld lines, dn %.6g cycles/m: amp^2/(2 dn) vs Gd worst %.3g; rho vs integral worst %.2g\n",
                static_cast<long>(l.amp_m.size()), l.dn, worst, worst_rho);
  assert_true(worst < 1e-12);
  // independent / identical: rho 0 / 1 on every line, the same lines and phases.
  r.tracks = cp::IsoRoad::Tracks::independent;
  const cp::IsoLines li = cp::iso8608_lines(r);
  r.tracks = cp::IsoRoad::Tracks::identical;
  const cp::IsoLines ld = cp::iso8608_lines(r);
  assert_true((li.rho.array() == 0.0).all() && (ld.rho.array() == 1.0).all());
  assert_true(li.phase_left == l.phase_left && ld.phase_other == l.phase_other);
  // A short component: 100 m from 250.01 m (node 10000, ~4000 nodes: 4096), unless
  // resolution_cycles_per_m asks for a longer period (0.002: >= 500 m, 20000 nodes: 32768).
  r.from_m = 250.01;
  r.road_end_m = 350.0;
  const cp::IsoLines ls = cp::iso8608_lines(r);
  assert_true(ls.node0 == 10000 && ls.nfft == 4096);
  r.resolution_cycles_per_m = 0.002;
  const cp::IsoLines lr = cp::iso8608_lines(r);
  assert_true(lr.nfft == 32768 && lr.dn <= 0.002);
  // Not reached: nothing to generate.
  r.from_m = 400.0;
  assert_true(cp::iso8608_lines(r).nfft == 0);
}

// At the nodes the table is the sum of the lines the contract states (heights and slopes,
// both tracks): the inverse transforms' scaling, sign and bins, and the right-track mix.
static void tabulated_nodes_are_the_sum_of_the_lines(void** state) {
  (void)state;
  cp::IsoRoad r = iso('C', 11, cp::IsoRoad::Tracks::isotropic, 300.0);
  r.from_m = 3.01;
  const cp::IsoLines l = cp::iso8608_lines(r);
  const cp::RoadProfile p({r}, {}, cp::Crown{}, -7.0, 301.0);
  const double s0 = static_cast<double>(l.node0) * kH;
  double worst = 0.0;
  for (long node : {800L, 2001L, 4938L, 10000L, 11960L}) {  // past the taper, before the end
    const double s = static_cast<double>(node) * kH;
    double z[2] = {0, 0}, dz[2] = {0, 0};
    for (Eigen::Index k = 0; k < l.amp_m.size(); ++k) {
      const double w = 2.0 * M_PI * l.n_cycles_per_m[k], th = w * (s - s0), a = l.amp_m[k];
      const double rho = l.rho[k], q = std::sqrt(1.0 - rho * rho);
      z[0] += a * std::sin(th + l.phase_left[k]);
      dz[0] += a * w * std::cos(th + l.phase_left[k]);
      z[1] += rho * a * std::sin(th + l.phase_left[k]) + q * a * std::sin(th + l.phase_other[k]);
      dz[1] += w * (rho * a * std::cos(th + l.phase_left[k]) + q * a * std::cos(th + l.phase_other[k]));
    }
    const Eigen::Vector2d gz = p.height_m(s), gd = p.slope(s);
    for (int t = 0; t < 2; ++t) {
      ASSERT_NEAR(gz[t], z[t], 1e-12);
      ASSERT_NEAR(gd[t], dz[t], 1e-11);
      worst = std::max({worst, std::fabs(gz[t] - z[t]), std::fabs(gd[t] - dz[t])});
    }
  }
  print_message("table vs direct sum of %ld lines at 5 nodes: worst %.2g\n",
                static_cast<long>(l.amp_m.size()), worst);
  // Beyond the generated length (road_end_m): no profile.
  ASSERT_NEAR(p.height_m(300.5)[0], 0.0, 0.0);
}

// The tabulated profile (what the tractor sees), sampled at the nodes of one whole period
// of the transform: the DFT power at the lines of each octave band equals the integral of
// Gd over the lines' cells [n_k - dn/2, n_k + dn/2] (the left track's line powers are
// exact; a taper shorter than a grid step zeroes node 0 only: a taper of metres would mix
// neighbouring lines with random phases by ~0.5 % per band): within 0.5 %. The isotropic
// right track's line k carries P_k (1 + 2 rho_k sqrt(1 - rho_k^2) cos(phase difference)), of
// mean P_k = Gd(n_k) dn and variance 2 P_k^2 rho_k^2 (1 - rho_k^2): its band power is checked
// within 4 standard deviations (+ 0.5 %). Independent tracks: both exact, slopes uncorrelated.
static void tabulated_profile_psd_per_octave_band(void** state) {
  (void)state;
  for (cp::IsoRoad::Tracks tracks : {cp::IsoRoad::Tracks::independent, cp::IsoRoad::Tracks::isotropic}) {
    const bool isotropic = tracks == cp::IsoRoad::Tracks::isotropic;
    const long n = 32768;  // generated nodes 0 .. 32767 (the first node at or past road_end)
    cp::IsoRoad r = iso('D', 42, tracks, (static_cast<double>(n) - 1.5) * kH);
    r.taper_m = 1e-3;
    const cp::IsoLines l = cp::iso8608_lines(r);
    assert_true(l.nfft == n && l.node0 == 0 && l.nodes == n);
    const cp::RoadProfile prof({r}, {}, cp::Crown{}, -1.0, static_cast<double>(n) * kH + 1.0);
    std::vector<double> z[2];
    double sl2 = 0.0, sr2 = 0.0, slr = 0.0;
    for (int t = 0; t < 2; ++t) z[t].resize(static_cast<std::size_t>(n));
    for (long j = 0; j < n; ++j) {
      const double s = static_cast<double>(j) * kH;
      const Eigen::Vector2d h = prof.height_m(s), g = prof.slope(s);
      z[0][static_cast<std::size_t>(j)] = h[0];
      z[1][static_cast<std::size_t>(j)] = h[1];
      sl2 += g[0] * g[0];
      sr2 += g[1] * g[1];
      slr += g[0] * g[1];
    }
    const double slope_corr = slr / std::sqrt(sl2 * sr2);
    print_message("%s: slope L/R correlation %.3f\n", isotropic ? "isotropic" : "independent", slope_corr);
    // Slopes: a flat spectrum over 0.02..3 cycles/m, weighted to the short waves where
    // rho ~ 0, so even the isotropic tracks' slopes are nearly uncorrelated.
    assert_true(std::fabs(slope_corr) < 0.1);
    // Octave bands [lo, 2 lo) from 0.02 cycles/m; the DFT at bin m is exact for the lines.
    for (double lo = 0.02; lo * 2.0 <= 3.0 + 1e-9; lo *= 2.0) {
      double got[2] = {0, 0}, want = 0.0, var = 0.0;
      double n_first = 0.0, n_last = 0.0;
      for (Eigen::Index k = 0; k < l.n_cycles_per_m.size(); ++k) {
        const double nk = l.n_cycles_per_m[k];
        if (nk < lo - 1e-12 || nk >= 2.0 * lo - 1e-12) continue;
        if (n_first == 0.0) n_first = nk;
        n_last = nk;
        const std::complex<double> rot = std::exp(std::complex<double>(0.0, -2.0 * M_PI * nk * kH));
        for (int t = 0; t < 2; ++t) {
          std::complex<double> acc = 0.0, ph = 1.0;
          for (long j = 0; j < n; ++j) {
            acc += z[t][static_cast<std::size_t>(j)] * ph;
            ph *= rot;
          }
          const double amp = 2.0 * std::abs(acc) / static_cast<double>(n);
          got[t] += 0.5 * amp * amp;
        }
        const double pk = cp::iso8608_psd_m3('D', nk) * l.dn;
        const double rho = isotropic ? nk * 2.0 * M_PI * 1.9 * std::cyl_bessel_k(1.0, 2.0 * M_PI * nk * 1.9) : 0.0;
        var += 2.0 * pk * pk * rho * rho * (1.0 - rho * rho);
      }
      want = gd_integral('D', n_first - 0.5 * l.dn, n_last + 0.5 * l.dn);
      const double tol_r = 0.005 * want + 4.0 * std::sqrt(var);
      print_message("  octave [%.3f, %.3f): L %.4g m^2, R %.4g, Gd integral %.4g (L %+.2f %%, R %+.2f %%, R tol %.2f %%)\n",
                    lo, 2 * lo, got[0], got[1], want, 100.0 * (got[0] / want - 1.0),
                    100.0 * (got[1] / want - 1.0), 100.0 * tol_r / want);
      ASSERT_REL(got[0], want, 0.005);
      ASSERT_NEAR(got[1], want, tol_r);
    }
  }
}

// The profile does not repeat on the road it covers: the normalised correlation of the
// slopes (flat spectrum: ~6000 independent values per km) with themselves shifted by p stays
// small for every lag from 1 m to half the 2 km road (a repeat gives 1; the old
// 0.002-cycles/m sum of sines repeated every 500 m). The check itself is shown to catch one.
static void profile_does_not_repeat(void** state) {
  (void)state;
  const cp::IsoRoad r = iso('B', 5, cp::IsoRoad::Tracks::isotropic, 2000.0);
  const cp::RoadProfile prof({r}, {}, cp::Crown{}, -1.0, 2001.0);
  const long first = static_cast<long>(20.0 / kH), last = static_cast<long>(1999.0 / kH);
  const long len = last - first + 1, max_lag = len / 2;
  // max over lags p in [1 m, len/2] of |sum x_j x_(j+p)| / sqrt(sum x_j^2 sum x_(j+p)^2),
  // both sums over the overlap; the lagged products by FFT (zero-padded: no wrap-around).
  const auto worst_lag = [&](const std::vector<double>& x, double& at_m) {
    const long nfft = pow2_at_least(2.0 * static_cast<double>(x.size()));
    std::vector<double> pad(static_cast<std::size_t>(nfft), 0.0), corr;
    std::copy(x.begin(), x.end(), pad.begin());
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> spec;
    fft.fwd(spec, pad);
    for (auto& c : spec) c = std::norm(c);
    fft.inv(corr, spec);
    std::vector<double> cum(x.size() + 1, 0.0);  // prefix sums of x^2
    for (std::size_t j = 0; j < x.size(); ++j) cum[j + 1] = cum[j] + x[j] * x[j];
    double worst = 0.0;
    for (long p = static_cast<long>(1.0 / kH); p <= max_lag; ++p) {
      const auto n = static_cast<std::size_t>(len - p), sp = static_cast<std::size_t>(p);
      const double e1 = cum[n], e2 = cum[n + sp] - cum[sp];
      const double c = std::fabs(corr[sp]) / std::sqrt(e1 * e2);
      if (c > worst) {
        worst = c;
        at_m = static_cast<double>(p) * kH;
      }
    }
    return worst;
  };
  for (int t = 0; t < 2; ++t) {
    std::vector<double> g(static_cast<std::size_t>(len));
    for (long j = 0; j < len; ++j) g[static_cast<std::size_t>(j)] = prof.slope(static_cast<double>(first + j) * kH)[t];
    double at_m = 0.0;
    const double worst = worst_lag(g, at_m);
    print_message("track %d: largest slope self-correlation for lags 1 m .. %.0f m: %.3f (at %.1f m)\n", t,
                  static_cast<double>(max_lag) * kH, worst, at_m);
    assert_true(worst < 0.2);
    // The same track made periodic (its first half twice) is caught at its period.
    std::vector<double> rep(g.begin(), g.begin() + max_lag);
    rep.insert(rep.end(), g.begin(), g.begin() + (len - max_lag));
    double rep_at = 0.0;
    assert_true(worst_lag(rep, rep_at) > 0.99 && std::fabs(rep_at - static_cast<double>(max_lag) * kH) < 1e-9);
  }
}

// The same scenario file gives the same road, bit for bit: twice, through ScenarioInputs,
// and for a shorter run (what --duration does: the ISO components were sized by the loader
// from the file's duration_s, so a Scenario with a shorter duration drives the same road).
static void same_scenario_same_profile_bitwise(void** state) {
  (void)state;
  const cp::Scenario s = cp::load_scenario(cp::resolve_data_file("road-rough-iso-c", "scenarios"));
  assert_true(s.road.iso.at(0).tracks == cp::IsoRoad::Tracks::isotropic);
  const cp::RoadProfile a = cp::make_road_profile(s), b = cp::make_road_profile(s);
  cp::Scenario shorter = s;
  shorter.duration_s = 5.0;
  const cp::RoadProfile c = cp::make_road_profile(shorter);
  const cp::ScenarioInputs in(shorter);
  assert_true(c.nodes() < a.nodes() / 5 && c.first_node() == a.first_node());
  long compared = 0;
  for (long j = 0; j + 1 < a.nodes(); ++j) {
    const double sm = static_cast<double>(a.first_node() + j) * kH;
    assert_true(a.height_m(sm) == b.height_m(sm) && a.slope(sm) == b.slope(sm));
    if (j + 1 < c.nodes()) {
      assert_true(a.height_m(sm) == c.height_m(sm) && a.slope(sm) == c.slope(sm));
      assert_true(a.height_m(sm) == in.road_profile()->height_m(sm));
      ++compared;
    }
  }
  print_message("%ld nodes equal twice; the first %ld also for a 5 s Scenario\n", a.nodes() - 1, compared);
  // A different seed is a different road.
  cp::Scenario other = s;
  other.road.iso[0].seed += 1;
  assert_true(cp::make_road_profile(other).height_m(100.0) != a.height_m(100.0));
}

static void identical_tracks_seed_and_shapes(void** state) {
  (void)state;
  cp::IsoRoad r = iso('B', 1, cp::IsoRoad::Tracks::identical, 250.0);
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
  Eigen::Vector2d z, dz;
  crown.crown(30.0, 1.0, z, dz);
  ASSERT_NEAR(z[0], 0.02, 1e-15);
  ASSERT_NEAR(z[1], -0.02, 1e-15);
  ASSERT_NEAR(dz[0], 0.0, 0.0);
  crown.crown(10.0, 1.0, z, dz);
  ASSERT_NEAR(z[0], 0.01, 1e-15);
  ASSERT_NEAR(dz[0], 0.02 * M_PI / 20.0, 1e-15);  // mid-ramp: sigma (pi / 2) / ramp
  ASSERT_NEAR(dz[1], -dz[0], 0.0);
  crown.crown(4.0, 1.0, z, dz);
  ASSERT_NEAR(z[0], 0.0, 0.0);
  ASSERT_NEAR(dz[0], 0.0, 0.0);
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
  // A profile whose durations are not powers of two, against a model written here: the
  // speed a raised cosine over each change, the acceleration its central difference, the
  // distance its integral (trapezoids); at() is the same state as the three.
  const cp::SpeedProfile odd(17.3, {{1.3, 3.7, 9.1}, {6.1, 2.9, 23.7}, {9.0, 1.1, 0.0}});
  const double change[3][3] = {{1.3, 3.7, 9.1}, {6.1, 2.9, 23.7}, {9.0, 1.1, 0.0}};
  auto speed_ref = [&](double t) {
    double v = 17.3;
    for (const auto& c : change) {
      if (t <= c[0]) break;
      if (t < c[0] + c[1]) return v + (c[2] - v) * 0.5 * (1.0 - std::cos(M_PI * (t - c[0]) / c[1]));
      v = c[2];
    }
    return v;
  };
  double dist = 0.0;
  const double hd = 1e-4;
  for (int k = 0; k < 120000; ++k) {
    const double t = k * hd;
    if (k % 1000 == 0) {
      const cp::SpeedProfile::State st = odd.at(t);
      ASSERT_NEAR(odd.speed_mps(t), speed_ref(t), 1e-12);
      ASSERT_NEAR(odd.distance_m(t), dist, 1e-6);
      ASSERT_NEAR(odd.accel_mps2(t), (speed_ref(t + 1e-6) - speed_ref(t - 1e-6)) / 2e-6, 1e-4);
      ASSERT_NEAR(st.speed_mps, odd.speed_mps(t), 0.0);
      ASSERT_NEAR(st.accel_mps2, odd.accel_mps2(t), 0.0);
      ASSERT_NEAR(st.distance_m, odd.distance_m(t), 0.0);
    }
    dist += 0.5 * hd * (speed_ref(t) + speed_ref(t + hd));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(iso8608_class_values),
      cmocka_unit_test(isotropic_correlation_is_the_2d_spectrum_integral),
      cmocka_unit_test(generator_lines_carry_the_class_psd),
      cmocka_unit_test(tabulated_nodes_are_the_sum_of_the_lines),
      cmocka_unit_test(tabulated_profile_psd_per_octave_band),
      cmocka_unit_test(profile_does_not_repeat),
      cmocka_unit_test(same_scenario_same_profile_bitwise),
      cmocka_unit_test(identical_tracks_seed_and_shapes),
      cmocka_unit_test(speed_profile_closed_form),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
