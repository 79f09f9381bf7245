// SPDX-License-Identifier: Apache-2.0
// test_vector_kernels.cpp — the compiled vector kernels CvodeSolver puts in the SUNDIALS
// vectors' operation tables (plant/src/cvode_solver.cpp) against the library's own serial
// kernels (N_VScale_Serial, N_VLinearSum_Serial, N_VLinearCombination_Serial,
// N_VWrmsNorm_Serial, N_VAbs_Serial, N_VInv_Serial), bit for bit: random vectors with zeros,
// signed zeros and both signs, the coefficients the library treats apart (1, -1, 0, a = b,
// a = -b), outputs that alias an input, 1 to 7 vectors in a combination, and lengths that are
// and are not a multiple of the combination's block of four.
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "cabsusp/plant/cvode_solver.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

namespace {

constexpr sunindextype kN = 8;   // the plant's state size (ERKStep's and CVODE's vectors)

struct Fixture {
  SUNContext ctx = nullptr;
  std::mt19937_64 rng{20261218};
  Fixture() { assert_int_equal(SUNContext_Create(nullptr, &ctx), 0); }
  ~Fixture() { SUNContext_Free(&ctx); }
  // A vector with the compiled kernels (patched) or the library's (plain).
  N_Vector make(bool patched, sunindextype n = kN) {
    N_Vector v = N_VNew_Serial(n, ctx);
    assert_non_null(v);
    assert_int_equal(N_VEnableFusedOps_Serial(v, SUNTRUE), 0);
    if (patched) cp::CvodeSolver::use_compiled_kernels(v);
    return v;
  }
  void fill(N_Vector v) {
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    double* d = NV_DATA_S(v);
    for (sunindextype j = 0; j < NV_LENGTH_S(v); ++j) {
      const auto pick = rng() % 8U;
      d[j] = pick == 0 ? 0.0 : pick == 1 ? -0.0 : u(rng) * (pick == 2 ? 1e-300 : pick == 3 ? 1e300 : 1.0);
    }
  }
};

bool same_bits(N_Vector a, N_Vector b) {
  const auto n = static_cast<std::size_t>(NV_LENGTH_S(a));
  return NV_LENGTH_S(b) == NV_LENGTH_S(a) && std::memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * n) == 0;
}

void copy(N_Vector from, N_Vector to) {
  std::memcpy(NV_DATA_S(to), NV_DATA_S(from), sizeof(double) * static_cast<std::size_t>(NV_LENGTH_S(from)));
}

const double kCoefficients[] = {1.0, -1.0, 0.0, -0.0, 0.5, -0.5, 3.0, 1e-7, -2.5e5};

}  // namespace

static void test_patched_table(void** state) {
  (void)state;
  Fixture f;
  N_Vector p = f.make(true);
  N_Vector q = N_VClone(p);           // a clone inherits the compiled kernels
  assert_ptr_not_equal(p->ops->nvlinearsum, N_VLinearSum_Serial);
  assert_ptr_equal(q->ops->nvlinearsum, p->ops->nvlinearsum);
  assert_ptr_equal(q->ops->nvlinearcombination, p->ops->nvlinearcombination);
  assert_ptr_equal(q->ops->nvscale, p->ops->nvscale);
  assert_ptr_equal(q->ops->nvwrmsnorm, p->ops->nvwrmsnorm);
  assert_ptr_not_equal(p->ops->nvabs, N_VAbs_Serial);
  assert_ptr_not_equal(p->ops->nvinv, N_VInv_Serial);
  assert_ptr_equal(q->ops->nvabs, p->ops->nvabs);
  assert_ptr_equal(q->ops->nvinv, p->ops->nvinv);
  N_VDestroy(q);
  N_VDestroy(p);
}

static void test_scale_and_linear_sum(void** state) {
  (void)state;
  Fixture f;
  N_Vector x = f.make(true), y = f.make(true), z = f.make(true);
  N_Vector xl = f.make(false), yl = f.make(false), zl = f.make(false);
  long cases = 0;
  for (int rep = 0; rep < 200; ++rep) {
    for (double a : kCoefficients) {
      for (double b : kCoefficients) {
        for (int alias = 0; alias < 3; ++alias) {   // z apart, z = x, z = y
          f.fill(x); f.fill(y); f.fill(z);
          copy(x, xl); copy(y, yl); copy(z, zl);
          N_Vector zz = alias == 1 ? x : alias == 2 ? y : z;
          N_Vector zzl = alias == 1 ? xl : alias == 2 ? yl : zl;
          N_VLinearSum(a, x, b, y, zz);          // through the patched table
          N_VLinearSum_Serial(a, xl, b, yl, zzl);
          assert_true(same_bits(zz, zzl));
          N_VScale(a, y, zz);
          N_VScale_Serial(a, yl, zzl);
          assert_true(same_bits(zz, zzl));
          N_VAbs(y, zz);
          N_VAbs_Serial(yl, zzl);
          assert_true(same_bits(zz, zzl));
          N_VInv(y, zz);  // signed zeros included: 1/±0 = ±inf
          N_VInv_Serial(yl, zzl);
          assert_true(same_bits(zz, zzl));
          ++cases;
        }
      }
    }
  }
  assert_true(cases == 200L * 81 * 3);
  for (N_Vector v : {x, y, z, xl, yl, zl}) N_VDestroy(v);
}

static void linear_combination_and_norm(sunindextype n, int reps) {
  Fixture f;
  constexpr int kMaxVec = 7;  // ERKStep's default table: up to 6 (5 stages and the state)
  std::vector<N_Vector> xs, xl;
  for (int i = 0; i < kMaxVec; ++i) { xs.push_back(f.make(true, n)); xl.push_back(f.make(false, n)); }
  N_Vector z = f.make(true, n), zl = f.make(false, n), w = f.make(true, n), wl = f.make(false, n);
  std::uniform_int_distribution<int> pick(0, sizeof kCoefficients / sizeof kCoefficients[0] - 1);
  for (int rep = 0; rep < reps; ++rep) {
    for (int nvec = 1; nvec <= kMaxVec; ++nvec) {
      for (int alias = 0; alias < 3; ++alias) {     // z apart, z = x[0], z = x[last]
        double c[kMaxVec];
        for (int i = 0; i < nvec; ++i) {
          c[i] = kCoefficients[pick(f.rng)];
          f.fill(xs[i]);
          copy(xs[i], xl[i]);
        }
        f.fill(z); copy(z, zl);
        N_Vector zz = alias == 1 ? xs[0] : alias == 2 ? xs[nvec - 1] : z;
        N_Vector zzl = alias == 1 ? xl[0] : alias == 2 ? xl[nvec - 1] : zl;
        assert_int_equal(N_VLinearCombination(nvec, c, xs.data(), zz), 0);
        assert_int_equal(N_VLinearCombination_Serial(nvec, c, xl.data(), zzl), 0);
        assert_true(same_bits(zz, zzl));
      }
    }
    f.fill(xs[0]); copy(xs[0], xl[0]);
    f.fill(w); copy(w, wl);
    const double got = N_VWrmsNorm(xs[0], w);
    const double want = N_VWrmsNorm_Serial(xl[0], wl);
    assert_memory_equal(&got, &want, sizeof got);
  }
  for (std::size_t i = 0; i < xs.size(); ++i) { N_VDestroy(xs[i]); N_VDestroy(xl[i]); }
  for (N_Vector v : {z, zl, w, wl}) N_VDestroy(v);
}

static void test_linear_combination_and_norm(void** state) {
  (void)state;
  linear_combination_and_norm(kN, 4000);
  // Lengths off the block of four (the remainder loop) and shorter than one block.
  for (sunindextype n : {1, 3, 5, 10, 11}) linear_combination_and_norm(n, 500);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_patched_table),
      cmocka_unit_test(test_scale_and_linear_sum),
      cmocka_unit_test(test_linear_combination_and_norm),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
