// SPDX-License-Identifier: Apache-2.0
// test_road_tractor.cpp — plant/src/tractor.cpp: the frame's beaming mode shape against the
// free-free beam solved here; the tractor's matrices, modes and frame motion (frame heave,
// cab-mount velocities with and without the beaming mode) against a hand-built linear model
// (equations of motion written out force by force); the wheelbase delay of the road input
// (scenario_inputs.cpp tractor_input).
#include <Eigen/Eigenvalues>
#include <complex>
#include <tuple>
#include <utility>
#include <vector>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/scenario.hpp"
#include "cabsusp/plant/scenario_inputs.hpp"
#include "cabsusp/plant/simulation.hpp"
#include "cabsusp/plant/tractor.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cd = std::complex<double>;

namespace {

cp::TractorParams tractor() {
  return cp::load_tractor_params(cp::resolve_data_file("tractor-class8", "params"));
}

// The first free-free bending mode of a uniform beam, from its boundary conditions alone:
// w'''' = beta^4 w on xi in [0, 1]; the combination A (cosh + cos) + B (sinh + sin) has zero
// moment and shear at xi = 0, zero moment at xi = 1 gives B/A = -(cosh b - cos b)/(sinh b -
// sin b), and zero shear there then needs cosh b cos b = 1 (root found here by bisection).
double free_free_beta() {
  double lo = 4.0, hi = 5.5;  // cosh cos - 1 < 0 at 4, > 0 at 5.5; the first root > 0
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::cosh(mid) * std::cos(mid) - 1.0 < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double beam_shape_xi(double xi) {
  static const double beta = free_free_beta();
  const double ratio = -(std::cosh(beta) - std::cos(beta)) / (std::sinh(beta) - std::sin(beta));
  const double u = beta * xi;
  return std::cosh(u) + std::cos(u) + ratio * (std::sinh(u) + std::sin(u));
}

double beam_shape(const cp::FrameBeaming& b, double x_m) {
  return beam_shape_xi((b.front_end_x_m - x_m) / (b.front_end_x_m - b.rear_end_x_m));
}

// Zero of f on [lo, hi] (a sign change) by bisection.
template <typename F>
double root(F f, double lo, double hi) {
  const bool up = f(lo) < 0.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) < 0.0) == up ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Composite Simpson on [a, b], 2000 panels.
template <typename F>
double simpson(F f, double a, double b) {
  const int n = 2000;
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

// Hand-built linear model, equation by equation. Unknowns Q = [z, phi, theta, (z_a, phi_a)
// x 3] and, with the beam, q_b last. Each row is the sum of the forces (moments) on one body
// (or the generalised force on q_b), element by element: an element between frame point P
// and axle point y stretches by e = z_a + y phi_a - h_P, with the frame point's height
// h_P = z + y phi - x theta + phi_b(x) q_b; it pulls the frame point up by k e (generalised
// forces dh_P/dQ_i k e) and the axle down by k e.
struct Hand {
  Eigen::MatrixXd m, c, k, ku, cu;  // M Qdd + C Qd + K Q = Ku u + Cu udot
};

Hand hand_model(const cp::TractorParams& p, bool beam) {
  Hand h;
  const int n = beam ? 10 : 9, ib = 9;
  h.m = Eigen::MatrixXd::Zero(n, n);
  h.c = h.m;
  h.k = h.m;
  h.ku = Eigen::MatrixXd::Zero(n, 6);
  h.cu = h.ku;
  h.m(0, 0) = p.sprung_mass_kg;
  h.m(1, 1) = p.jx_kg_m2;
  h.m(2, 2) = p.jy_kg_m2;
  if (beam) {
    // Kinetic energy 1/2 m_b qd_b^2 (no cross terms: orthogonal to the rigid motions), strain
    // energy 1/2 k_b q_b^2, dissipation 1/2 c_b qd_b^2.
    const double w = 2.0 * M_PI * p.beaming.frequency_hz;
    h.m(ib, ib) = p.beaming.modal_mass_kg;
    h.k(ib, ib) = p.beaming.modal_mass_kg * w * w;
    h.c(ib, ib) = 2.0 * p.beaming.damping_ratio * p.beaming.modal_mass_kg * w;
  }
  for (int ax = 0; ax < 3; ++ax) {
    const cp::TractorAxle& x = p.axles[static_cast<std::size_t>(ax)];
    const int za = 3 + 2 * ax, pa = za + 1;
    h.m(za, za) = x.mass_kg;
    h.m(pa, pa) = x.jx_kg_m2;
    for (double sgn : {1.0, -1.0}) {
      const double y = sgn * x.spring_half_spacing_m;
      // dh_P/dQ of the frame point over the spring.
      std::vector<std::pair<int, double>> lever = {{0, 1.0}, {1, y}, {2, -x.x_m}};
      if (beam) lever.emplace_back(ib, beam_shape(p.beaming, x.x_m));
      for (auto [mat, kk] : {std::pair{&h.k, x.k_spring_n_per_m}, std::pair{&h.c, x.c_damper_n_s_per_m}}) {
        // Frame rows: +lever_i kk e, e = z_a + y phi_a - sum_j lever_j Q_j (unknowns to the left).
        for (auto [i, li] : lever) {
          (*mat)(i, za) -= li * kk;
          (*mat)(i, pa) -= li * kk * y;
          for (auto [j, lj] : lever) (*mat)(i, j) += li * kk * lj;
        }
        // Axle heave row: -kk e; axle roll row: -y kk e.
        (*mat)(za, za) += kk;
        (*mat)(za, pa) += kk * y;
        (*mat)(pa, za) += kk * y;
        (*mat)(pa, pa) += kk * y * y;
        for (auto [j, lj] : lever) {
          (*mat)(za, j) -= kk * lj;
          (*mat)(pa, j) -= kk * y * lj;
        }
      }
      // Tire at y_t: force kt (u - z_a - y_t phi_a) + ct (udot - ...) on the axle.
      const double yt = sgn * x.tire_half_track_m;
      const int w = 2 * ax + (sgn > 0 ? 0 : 1);
      for (auto [mat, in, kk] : {std::tuple{&h.k, &h.ku, x.k_tire_n_per_m},
                                 std::tuple{&h.c, &h.cu, x.c_tire_n_s_per_m}}) {
        (*mat)(za, za) += kk;
        (*mat)(za, pa) += kk * yt;
        (*mat)(pa, za) += kk * yt;
        (*mat)(pa, pa) += kk * yt * yt;
        (*in)(za, w) += kk;
        (*in)(pa, w) += kk * yt;
      }
    }
  }
  return h;
}

// Steady response Q e^{iwt} to wheel heights U e^{iwt} (complex, per wheel).
Eigen::VectorXcd response(const Hand& h, double w, const Eigen::Matrix<cd, 6, 1>& u) {
  const cd iw(0.0, w);
  const Eigen::MatrixXcd a = h.k.cast<cd>() + iw * h.c.cast<cd>() - w * w * h.m.cast<cd>();
  const Eigen::VectorXcd f = (h.ku.cast<cd>() + iw * h.cu.cast<cd>()) * u;
  return a.fullPivLu().solve(f);
}

// Vertical velocity of frame point (x, y) in the response Q: iw (z + y phi - x theta +
// phi_b(x) q_b).
cd point_velocity(const cp::TractorParams& p, const Eigen::VectorXcd& q, double w, double x, double y) {
  cd h = q[0] + y * q[1] - x * q[2];
  if (q.size() == 10) h += beam_shape(p.beaming, x) * q[9];
  return cd(0.0, w) * h;
}

// A sine road of amplitude amp reaching wheel i delay_s[i] later (flat before that).
struct SineRoad {
  double w = 0.0, amp = 0.0;
  Eigen::Matrix<double, 6, 1> delay_s = Eigen::Matrix<double, 6, 1>::Zero();
  cp::TractorInput at(double t) const {
    cp::TractorInput in;
    for (int i = 0; i < 6; ++i) {
      const double tt = t - delay_s[i];
      in.z_m[i] = tt < 0.0 ? 0.0 : amp * std::sin(w * tt);
      in.zdot_mps[i] = tt < 0.0 ? 0.0 : amp * w * std::cos(w * tt);
    }
    return in;
  }
  // Complex amplitudes U with u = Re(U e^{iwt}): a sine is amp e^{-i pi/2}, delayed.
  Eigen::Matrix<cd, 6, 1> phasor() const {
    Eigen::Matrix<cd, 6, 1> u;
    for (int i = 0; i < 6; ++i) u[i] = amp * cd(0.0, -1.0) * std::exp(cd(0.0, -w * delay_s[i]));
    return u;
  }
};

// Steady-state complex amplitude of signal(j) (grid step 1 ms) at w: its projection on
// e^{-iwt} over whole periods in the last 6 s of `count` grid points.
template <typename Signal>
cd project(Signal signal, long count, double w) {
  const double f_hz = w / (2.0 * M_PI);
  const long periods = static_cast<long>(std::floor(6.0 * f_hz));
  const long n = static_cast<long>(std::llround(periods / f_hz / 1e-3));
  const long j0 = count - 2 - n;
  cd acc = 0.0;
  for (long j = j0; j < j0 + n; ++j) acc += signal(j) * std::exp(cd(0.0, -w * static_cast<double>(j) * 1e-3));
  return 2.0 * acc / static_cast<double>(n);
}

// The cab-mount velocities of FrameMotion for a sine road against the hand-built model's
// (mount order rear L, rear R, front L, front R); returns the largest relative error.
double mount_error(const cp::TractorParams& p, const SineRoad& road, const Hand& hand) {
  const cp::FrameMotion fm(p, 12.0, 1e-3, [&](double t) { return road.at(t); });
  const Eigen::VectorXcd q = response(hand, road.w, road.phasor());
  const double mx[4] = {p.cab_rear_x_m, p.cab_rear_x_m, p.cab_front_x_m, p.cab_front_x_m};
  const double my[4] = {p.cab_rear_half_width_m, -p.cab_rear_half_width_m, p.cab_front_half_width_m,
                        -p.cab_front_half_width_m};
  double worst = 0.0;
  for (int m = 0; m < 4; ++m) {
    const cd got = project([&](long j) { return fm.velocity_mps(static_cast<double>(j) * 1e-3)[m]; },
                           fm.size(), road.w);
    const cd want = point_velocity(p, q, road.w, mx[m], my[m]);
    print_message("  mount %d (x %.2f, y %+.2f): |v| sim %.6f, hand-built %.6f m/s, phase %.4f vs %.4f\n", m,
                  mx[m], my[m], std::abs(got), std::abs(want), std::arg(got), std::arg(want));
    worst = std::max(worst, std::abs(got - want) / std::abs(want));
  }
  return worst;
}

// Eigenvalues (upper half plane) of [0 I; -M^-1 K, -M^-1 C] with, per mode, the share of
// its kinetic energy in coordinate `coord`.
std::vector<std::pair<cd, double>> modes(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                                         const Eigen::MatrixXd& k, int coord) {
  const long n = m.rows();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -m.inverse() * k;
  a.bottomRightCorner(n, n) = -m.inverse() * c;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  std::vector<std::pair<cd, double>> out;
  for (long i = 0; i < 2 * n; ++i) {
    const cd l = es.eigenvalues()[i];
    if (l.imag() <= 0.0) continue;
    const Eigen::VectorXcd v = es.eigenvectors().col(i).tail(n);
    double total = 0.0;
    for (long j = 0; j < n; ++j) total += m(j, j) * std::norm(v[j]);
    out.emplace_back(l, m(coord, coord) * std::norm(v[coord]) / total);
  }
  return out;
}

}  // namespace

// The mode shape against the free-free beam solved above, and its properties: phi = 2 at
// the ends, mean phi^2 = 1, nodes at xi = 0.2242 and 0.7758, orthogonal to a uniform beam's
// heave and pitch, free ends (no moment, no shear); the shipped file's nodes and mount values.
static void beaming_shape_is_the_free_free_beam_mode(void** state) {
  (void)state;
  const cp::TractorParams p = tractor();
  const cp::FrameBeaming& b = p.beaming;
  const double xf = b.front_end_x_m, xr = b.rear_end_x_m, len = xf - xr;
  print_message("beta L = %.12f\n", free_free_beta());
  ASSERT_NEAR(free_free_beta(), 4.730040745, 1e-9);
  for (int i = 0; i <= 100; ++i) {
    const double x = xf - len * i / 100.0;
    ASSERT_NEAR(b.shape(x), beam_shape(b, x), 1e-11);
  }
  ASSERT_NEAR(b.shape(xf), 2.0, 1e-11);
  ASSERT_NEAR(b.shape(xr), 2.0, 1e-11);
  auto phi_xi = [&](double xi) { return b.shape(xf - xi * len); };
  const double n1 = root(phi_xi, 0.0, 0.5), n2 = root(phi_xi, 0.5, 1.0);
  print_message("nodes at xi = %.6f, %.6f (x = %.4f, %.4f m)\n", n1, n2, xf - n1 * len, xf - n2 * len);
  ASSERT_NEAR(n1, 0.2242, 1e-4);
  ASSERT_NEAR(n2, 0.7758, 1e-4);
  ASSERT_NEAR(n1, root(beam_shape_xi, 0.0, 0.5), 1e-10);
  ASSERT_NEAR(simpson([&](double xi) { return phi_xi(xi) * phi_xi(xi); }, 0.0, 1.0), 1.0, 1e-9);
  ASSERT_NEAR(simpson(phi_xi, 0.0, 1.0), 0.0, 1e-9);  // orthogonal to heave
  ASSERT_NEAR(simpson([&](double xi) { return phi_xi(xi) * (xi - 0.5); }, 0.0, 1.0), 0.0, 1e-9);  // pitch
  // Free ends: phi'' = phi''' = 0 (central differences in xi; the formula extends past the ends).
  const double h = 1e-3;
  for (double xi : {0.0, 1.0}) {
    const double d2 = (phi_xi(xi + h) - 2.0 * phi_xi(xi) + phi_xi(xi - h)) / (h * h);
    const double d3 = (phi_xi(xi + 2 * h) - 2.0 * phi_xi(xi + h) + 2.0 * phi_xi(xi - h) - phi_xi(xi - 2 * h)) /
                      (2.0 * h * h * h);
    print_message("xi = %.0f: phi'' %.3g, phi''' %.3g (interior scale %.3g)\n", xi, d2, d3,
                  std::pow(free_free_beta(), 3.0));
    ASSERT_NEAR(d2, 0.0, 1e-3);
    ASSERT_NEAR(d3, 0.0, 1e-2);
  }
  // The shipped frame (all values from the file): the front node just behind the front cab
  // mounts (between them and the rear ones), the rear mounts near the antinode.
  const double x_node = xf - n1 * len;
  print_message("front node x %.3f m, front mounts x %.2f (phi %.4f), rear mounts x %.2f (phi %.4f)\n", x_node,
                p.cab_front_x_m, b.shape(p.cab_front_x_m), p.cab_rear_x_m, b.shape(p.cab_rear_x_m));
  assert_true(x_node < p.cab_front_x_m && x_node > p.cab_rear_x_m && p.cab_front_x_m - x_node < 0.3);
  ASSERT_NEAR(b.shape(p.cab_rear_x_m), beam_shape_xi(0.5), 0.02);  // the antinode: mid-length
  // Modal stiffness and damping from f_b, zeta_b, m_b.
  const double w = 2.0 * M_PI * b.frequency_hz;
  ASSERT_REL(b.stiffness_n_per_m(), b.modal_mass_kg * w * w, 1e-12);
  ASSERT_REL(b.damping_n_s_per_m(), 2.0 * b.damping_ratio * b.modal_mass_kg * w, 1e-12);
}

// The model's M, C, K and input matrices against the hand-built ones, and its modes: one
// dominated by q_b near f_b, at the frequency of the beam coupled to the axles through the
// suspensions (hand-built reduced model: frame rigid body held still, the beam and the three
// axle heaves; the rigid-body modes at 1-2 Hz are far below it).
static void tractor_modes_match_hand_built_model(void** state) {
  (void)state;
  const cp::TractorParams p = tractor();
  const cp::TractorModel model(p);
  const Hand h = hand_model(p, true);
  assert_true(model.mass().rows() == 10);
  ASSERT_NEAR((model.mass() - h.m).norm(), 0.0, 1e-9 * h.m.norm());
  ASSERT_NEAR((model.stiffness() - h.k).norm(), 0.0, 1e-9 * h.k.norm());
  ASSERT_NEAR((model.damping() - h.c).norm(), 0.0, 1e-9 * h.c.norm());
  ASSERT_NEAR((model.input_stiffness() - h.ku).norm(), 0.0, 1e-9 * h.ku.norm());
  ASSERT_NEAR((model.input_damping() - h.cu).norm(), 0.0, 1e-9 * h.cu.norm());

  // The library's modes (from its own A matrix), q_b's energy share each.
  const Eigen::MatrixXd a = model.a();
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  int beaming = 0;
  cd lb;
  for (long i = 0; i < a.rows(); ++i) {
    const cd l = es.eigenvalues()[i];
    if (l.imag() <= 0.0) continue;
    const Eigen::VectorXcd v = es.eigenvectors().col(i).tail(10);
    double total = 0.0;
    for (int j = 0; j < 10; ++j) total += h.m(j, j) * std::norm(v[j]);
    const double share = h.m(9, 9) * std::norm(v[9]) / total;
    print_message("mode %.3f Hz (zeta %.3f), q_b share %.3f\n", std::abs(l) / (2 * M_PI), -l.real() / std::abs(l),
                  share);
    if (share > 0.5) {
      ++beaming;
      lb = l;
    }
  }
  assert_true(beaming == 1);

  // Reduced hand model [q_b, z_steer, z_d1, z_d2]: both sides of an axle act together (the
  // mode is the same on both rails, axle roll is not driven).
  Eigen::Matrix4d mr = Eigen::Matrix4d::Zero(), kr = mr, cr = mr;
  const double wb = 2.0 * M_PI * p.beaming.frequency_hz;
  mr(0, 0) = p.beaming.modal_mass_kg;
  kr(0, 0) = p.beaming.modal_mass_kg * wb * wb;
  cr(0, 0) = 2.0 * p.beaming.damping_ratio * p.beaming.modal_mass_kg * wb;
  for (int ax = 0; ax < 3; ++ax) {
    const cp::TractorAxle& x = p.axles[static_cast<std::size_t>(ax)];
    const double phi = beam_shape(p.beaming, x.x_m);
    mr(ax + 1, ax + 1) = x.mass_kg;
    for (auto [mat, ks, kt] : {std::tuple{&kr, x.k_spring_n_per_m, x.k_tire_n_per_m},
                               std::tuple{&cr, x.c_damper_n_s_per_m, x.c_tire_n_s_per_m}}) {
      (*mat)(0, 0) += 2.0 * ks * phi * phi;
      (*mat)(0, ax + 1) -= 2.0 * ks * phi;
      (*mat)(ax + 1, 0) -= 2.0 * ks * phi;
      (*mat)(ax + 1, ax + 1) += 2.0 * (ks + kt);
    }
  }
  double f_red = 0.0, z_red = 0.0, best = 0.0;
  for (auto [l, share] : modes(mr, cr, kr, 0)) {
    if (share > best) {
      best = share;
      f_red = std::abs(l) / (2 * M_PI);
      z_red = -l.real() / std::abs(l);
    }
  }
  const double f_got = std::abs(lb) / (2 * M_PI), z_got = -lb.real() / std::abs(lb);
  print_message("beaming: model %.4f Hz (zeta %.4f), reduced hand model %.4f Hz (zeta %.4f), uncoupled %.2f Hz\n",
                f_got, z_got, f_red, z_red, p.beaming.frequency_hz);
  ASSERT_REL(f_got, f_red, 2e-3);
  ASSERT_NEAR(z_got, z_red, 3e-3);
  // The suspensions stiffen it a little: 2 k_s phi(x_a)^2 per axle is a few % of k_b.
  assert_true(f_got > p.beaming.frequency_hz && f_got < 1.05 * p.beaming.frequency_hz);
}

static void frame_heave_matches_hand_built_model(void** state) {
  (void)state;
  const cp::TractorParams p = tractor();
  const Hand hand = hand_model(p, true);
  for (double f_hz : {1.0, 2.5, 7.0, 8.0}) {
    SineRoad road;
    road.w = 2.0 * M_PI * f_hz;
    road.amp = 0.005;
    const cp::FrameMotion fm(p, 12.0, 1e-3, [&](double t) { return road.at(t); });
    const cd got = project([&](long j) { return fm.frame(j)[0]; }, fm.size(), road.w);
    const cd want = response(hand, road.w, road.phasor())[0];
    print_message("%.1f Hz: heave sim %.6f, hand-built %.6f m, phase %.5f vs %.5f rad\n", f_hz, std::abs(got),
                  std::abs(want), std::arg(got), std::arg(want));
    assert_true(std::abs(got - want) <= 0.01 * std::abs(want));
    const cd qb = project([&](long j) { return fm.frame(j)[3]; }, fm.size(), road.w);
    const cd qb_want = response(hand, road.w, road.phasor())[9];
    assert_true(std::abs(qb - qb_want) <= 0.01 * std::abs(qb_want));
  }
}

// The frame velocity at the four cab mounts for a sine road at and around the beaming mode,
// arriving at each axle with the wheelbase delay at 35 mph, against the hand-built 10-DOF
// response; the rear mounts (near the antinode) move far from the rigid frame's motion there.
static void cab_mount_velocity_matches_hand_built_model(void** state) {
  (void)state;
  const cp::TractorParams p = tractor();
  const Hand beam = hand_model(p, true), rigid = hand_model(p, false);
  const double v = 35.0 * 0.44704;
  for (double f_hz : {6.0, 7.1, 8.5}) {
    SineRoad road;
    road.w = 2.0 * M_PI * f_hz;
    road.amp = 0.002;
    for (int i = 0; i < 6; ++i) road.delay_s[i] = p.axle_offset_m(i / 2) / v;
    print_message("%.1f Hz:\n", f_hz);
    assert_true(mount_error(p, road, beam) <= 0.01);
    const cd vb = point_velocity(p, response(beam, road.w, road.phasor()), road.w, p.cab_rear_x_m, 0.0);
    const cd vr = point_velocity(p, response(rigid, road.w, road.phasor()), road.w, p.cab_rear_x_m, 0.0);
    print_message("  rear mount |v| with beaming %.5f, rigid %.5f m/s\n", std::abs(vb), std::abs(vr));
    if (f_hz == 7.1) assert_true(std::abs(vb) > 2.0 * std::abs(vr));
  }
}

// With a modal mass so large the mode cannot move, the cab mounts move as on the rigid
// frame (the hand-built 9-DOF model without q_b).
static void huge_modal_mass_gives_the_rigid_frame(void** state) {
  (void)state;
  cp::TractorParams p = tractor();
  p.beaming.modal_mass_kg = 1.0e12;
  const Hand rigid = hand_model(p, false);
  const double v = 35.0 * 0.44704;
  for (double f_hz : {1.2, 7.0}) {
    SineRoad road;
    road.w = 2.0 * M_PI * f_hz;
    road.amp = 0.002;
    for (int i = 0; i < 6; ++i) road.delay_s[i] = p.axle_offset_m(i / 2) / v;
    print_message("%.1f Hz, m_b = 1e12 kg:\n", f_hz);
    assert_true(mount_error(p, road, rigid) <= 0.01);
  }
}

static void bump_reaches_drive_axles_wheelbase_over_speed_later(void** state) {
  (void)state;
  cp::Scenario s = plant_test::still(3.0, true);
  s.kind = cp::Scenario::Kind::road;
  s.road.tractor = tractor();
  s.road.speed_mps = 35.0 * 0.44704;
  cp::RoadBump b;
  b.at_m = 8.0;
  b.length_m = 1.5;
  b.height_m = 0.03;
  s.road.bumps.push_back(b);
  const cp::ScenarioInputs in(s);
  const double v = s.road.speed_mps;
  const double t_steer = b.at_m / v;  // steer axle reaches the bump
  for (int a = 1; a < 3; ++a) {
    const double delay = s.road.tractor.axle_offset_m(a) / v;
    print_message("axle %d: %.4f m behind, delay %.6f s\n", a, s.road.tractor.axle_offset_m(a), delay);
    for (double u : {0.1, 0.25, 0.5, 0.77, 0.9}) {
      const double t = t_steer + u * b.length_m / v;
      const cp::TractorInput front = in.tractor_input(t), back = in.tractor_input(t + delay);
      assert_true(front.z_m[0] > 0.0);
      ASSERT_NEAR(back.z_m[2 * a], front.z_m[0], 1e-12);
      ASSERT_NEAR(back.z_m[2 * a + 1], front.z_m[1], 1e-12);
      ASSERT_NEAR(back.zdot_mps[2 * a], front.zdot_mps[0], 1e-10);
      // Just before the delay has passed, the drive axle is still on flat road.
      assert_true(in.tractor_input(t_steer + delay - 1e-6).z_m[2 * a] == 0.0);
    }
  }
  // Both tracks, steer first: nothing anywhere before the steer axle reaches the bump, and
  // the frame is still until then.
  assert_true(in.tractor_input(t_steer - 1e-6).z_m.cwiseAbs().maxCoeff() == 0.0);
  assert_true(in.frame_velocity(t_steer - 2e-3).cwiseAbs().maxCoeff() == 0.0);
  assert_true(in.front_frame_velocity(t_steer + 0.05).cwiseAbs().maxCoeff() > 1e-3);
}

// The frame-motion table ends at its last grid point, one step past duration_s: up to
// there it interpolates (the endpoints are grid values), past it RunError, never a cubic
// extrapolated into nonsense. Before 0: the values at 0.
static void frame_motion_table_refuses_past_its_end(void** state) {
  (void)state;
  const cp::TractorParams p = cp::load_tractor_params(cp::resolve_data_file("tractor-class8", "params"));
  const double h = 1e-3, dur = 0.0505;
  cp::TractorInput in;
  in.z_m.setConstant(0.01);  // a 10 mm step under every wheel at t = 0: the frame moves
  const cp::FrameMotion fm(p, dur, h, [&](double) { return in; });
  assert_int_equal(fm.size(), 52);  // floor(50.5) + 2 grid points: 0 .. 51 ms
  ASSERT_NEAR(fm.end_s(), 0.051, 1e-15);
  assert_true(fm.velocity_mps(fm.end_s()).allFinite());
  assert_true((fm.velocity_mps(-1.0) - fm.velocity_mps(0.0)).norm() == 0.0);
  for (double t : {0.0511, 0.06, 6.0, 60.0, 1e9}) {
    bool threw = false;
    try {
      (void)fm.velocity_mps(t);
    } catch (const cp::RunError& e) {
      threw = std::string(e.what()).find("past the end") != std::string::npos;
    }
    assert_true(threw);
    threw = false;
    try {
      (void)fm.displacement_m(t);
    } catch (const cp::RunError&) {
      threw = true;
    }
    assert_true(threw);
  }
}

// A simulation steps to its scenario's end and no further: the road scenario's inputs are
// tabulated for duration_s only (before the fix, 60 s of a 6 s scenario ran on an
// extrapolated table: u_L 591 m/s).
static void simulation_refuses_to_step_past_the_scenario(void** state) {
  (void)state;
  const cp::Params prm = plant_test::params("table-3.2");
  cp::Scenario sc = cp::load_scenario(cp::resolve_data_file("road-bump-35mph", "scenarios"));
  sc.duration_s = 0.02;
  cp::Simulation sim(prm, sc, cp::DamperKind::stock);
  for (int k = 0; k < 20; ++k) sim.step();
  ASSERT_NEAR(sim.t(), 0.02, 1e-12);
  bool threw = false;
  try {
    sim.step();
  } catch (const cp::RunError& e) {
    threw = std::string(e.what()).find("past the end of scenario road-bump-35mph") != std::string::npos;
  }
  assert_true(threw);
  cp::Scenario still = plant_test::still(0.0105, true);  // off the 1 ms grid: 11 steps (10.5 rounds up)
  cp::Simulation s2(prm, still, cp::DamperKind::stock);
  for (int k = 0; k < 11; ++k) s2.step();
  threw = false;
  try {
    s2.step();
  } catch (const cp::RunError&) {
    threw = true;
  }
  assert_true(threw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(beaming_shape_is_the_free_free_beam_mode),
      cmocka_unit_test(tractor_modes_match_hand_built_model),
      cmocka_unit_test(frame_heave_matches_hand_built_model),
      cmocka_unit_test(cab_mount_velocity_matches_hand_built_model),
      cmocka_unit_test(huge_modal_mass_gives_the_rigid_frame),
      cmocka_unit_test(bump_reaches_drive_axles_wheelbase_over_speed_later),
      cmocka_unit_test(frame_motion_table_refuses_past_its_end),
      cmocka_unit_test(simulation_refuses_to_step_past_the_scenario),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
