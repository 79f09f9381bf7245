// SPDX-License-Identifier: Apache-2.0
// test_cli.cpp — the cabsusp-plant program: output formats and exit statuses.
// argv[1] is the path of the cabsusp-plant binary.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "plant_test.hpp"  // last: cmocka.h

namespace fs = std::filesystem;

namespace {

std::string g_exe;
fs::path g_dir;

struct Result {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result run(const std::string& args) {
  const fs::path o = g_dir / "stdout", e = g_dir / "stderr";
  const std::string cmd = "'" + g_exe + "' " + args + " >'" + o.string() + "' 2>'" + e.string() + "'";
  const int rc = std::system(cmd.c_str());
  Result r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(o), slurp(e)};
  return r;
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

// One line per mode, then one roll-stiffness line whose figures match the parameter file:
// springs 2 k_f w_f^2 + (k_RL + k_RR) w_r^2 (corners at y = +-w_f, +-w_r), bar as given.
static void modes_prints_one_line_per_mode(void** state) {
  (void)state;
  for (const char* p : {"table-3.2", "nominal", "lab-3.5hz"}) {
    const Result r = run(std::string("modes --params ") + p);
    print_message("%s:\n%s", p, r.out.c_str());
    assert_int_equal(r.status, 0);
    std::istringstream in(r.out);
    std::string line;
    int n = 0;
    const std::regex re("^mode=[a-z_0-9A-Z]+ f_hz=[0-9.e+-]+ zeta=[0-9.e+-]+$");
    const std::regex stiff("^stiffness=roll springs_n_m_per_rad=([0-9.e+-]+) "
                           "bar_n_m_per_rad=([0-9.e+-]+) total_n_m_per_rad=([0-9.e+-]+)$");
    std::smatch m;
    bool last_is_stiffness = false;
    double got[3] = {0.0, 0.0, 0.0};  // springs, bar, total
    while (std::getline(in, line)) {
      assert_false(last_is_stiffness);  // the stiffness line comes last
      if (std::regex_match(line, m, stiff)) {
        for (int i = 0; i < 3; ++i) got[i] = std::stod(m[i + 1]);
        last_is_stiffness = true;
        continue;
      }
      assert_true(std::regex_match(line, re));
      ++n;
    }
    assert_true(n >= 3);
    assert_true(last_is_stiffness);
    const cabsusp::plant::Params par = plant_test::params(p);
    const double wf = par.w_front_m, wr = par.w_rear_m;
    const double springs = (par.k_n_per_m[0] + par.k_n_per_m[1]) * wf * wf +
                           (par.k_n_per_m[2] + par.k_n_per_m[3]) * wr * wr;
    ASSERT_REL(got[0], springs, 1e-5);  // printed to 6 digits
    ASSERT_REL(got[1], par.anti_roll_n_m_per_rad, 1e-5);
    ASSERT_REL(got[2], springs + par.anti_roll_n_m_per_rad, 1e-5);
  }
  const Result mr = run("modes --damper mr --current-a 1.0");
  assert_int_equal(mr.status, 0);
  assert_true(contains(mr.out, "mode=current_lag_L f_hz=19.8944"));
}

static void run_writes_the_trace(void** state) {
  (void)state;
  const fs::path csv = g_dir / "trace.csv";
  const Result r = run("run --params table-3.2 --scenario bump-rear-left --damper mr --current-a 1 --out '" +
                       csv.string() + "'");
  print_message("%s", r.out.c_str());
  assert_int_equal(r.status, 0);
  assert_true(contains(r.out, "bump_stop_impacts="));
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  const std::string want =
      "t_s,d_L_m,d_R_m,vrel_L_mps,vrel_R_mps,a_L_mps2,a_R_mps2,i_L_A,i_R_A,adc_llv,adc_rlv,"
      "adc_vrel_l,adc_vrel_r,adc_acc_l,adc_acc_r";
  assert_true(header.rfind(want, 0) == 0);
  long rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  assert_int_equal(rows, 5001);  // 0 .. 5 s at 1 kHz
  assert_true(last.rfind("5.000,", 0) == 0);
}

// --duration cuts the run short; the last line reports CVODE's work. A BDF step takes at
// least one right-hand-side evaluation (the Newton iteration) and the dense solver needs
// at least one Jacobian, so the counts are ordered, whatever their values.
static void run_duration_and_solver_statistics(void** state) {
  (void)state;
  const fs::path csv = g_dir / "short.csv";
  const Result r = run("run --scenario lab-heave-3.5hz --duration 2 --out '" + csv.string() + "'");
  print_message("%s", r.out.c_str());
  assert_int_equal(r.status, 0);
  std::ifstream in(csv);
  std::string line, last;
  long rows = -1;  // the header
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  assert_int_equal(rows, 2001);  // 0 .. 2 s at 1 kHz, not the scenario's 20 s
  assert_true(last.rfind("2.000,", 0) == 0);
  std::smatch m;
  const std::regex re("sim_s=2\\.000 wall_s=[0-9.]+ sim_per_wall=[0-9.]+ solver_steps=([0-9]+) "
                      "rhs_evals=([0-9]+) jac_evals=([0-9]+) restarts=([0-9]+)");
  assert_true(std::regex_search(r.out, m, re));
  const long steps = std::stol(m[1]), rhs = std::stol(m[2]), jac = std::stol(m[3]);
  assert_true(steps >= 2000);  // CVODE stops at every 1 ms sample
  assert_true(rhs >= steps);
  assert_true(jac >= 1 && jac <= steps);
  const Result longer = run("run --scenario lab-heave-3.5hz --duration 21 --out '" + csv.string() + "'");
  print_message("%s", longer.err.c_str());
  assert_int_equal(longer.status, 2);
  assert_true(contains(longer.err, "--duration: 21 s is past the end of scenario lab-heave-3.5hz"));
}

// --integrator erk: ERKStep's work (fewer steps than samples: with the command held it steps
// across samples and interpolates them; an explicit method takes several RHS evaluations per
// step and no Jacobian) and the trace format in the summary;
// --out F.npy writes a .npy file (NumPy's magic, version 1.0, a header naming t_s and the
// row count); a bad --integrator or --rtol out of range exits 2 naming the option.
static void run_integrator_and_npy(void** state) {
  (void)state;
  const fs::path npy = g_dir / "short.npy";
  const Result r = run("run --scenario lab-heave-3.5hz --duration 2 --integrator erk --out '" +
                       npy.string() + "'");
  print_message("%s", r.out.c_str());
  assert_int_equal(r.status, 0);
  std::smatch m;
  const std::regex re("solver_steps=([0-9]+) rhs_evals=([0-9]+) jac_evals=0 restarts=0 "
                      "integrator=erk trace=npy");
  assert_true(std::regex_search(r.out, m, re));
  const long steps = std::stol(m[1]), rhs = std::stol(m[2]);
  assert_true(steps > 0 && steps < 2000);
  assert_true(rhs >= 3 * steps);
  const std::string data = slurp(npy);
  assert_true(data.compare(0, 8, std::string("\x93NUMPY\x01\x00", 8)) == 0);
  const std::size_t header_len =
      static_cast<unsigned char>(data[8]) + 256u * static_cast<unsigned char>(data[9]);
  assert_int_equal((10 + header_len) % 64, 0);
  const std::string header = data.substr(10, header_len);
  assert_true(contains(header, "('t_s', '<f8')"));
  assert_true(contains(header, "'shape': (2001,)"));
  assert_int_equal(data.size(), 10 + header_len + 2001 * 28 * 8);  // 28 float64 columns
  const Result bad = run("run --scenario lab-heave-3.5hz --duration 2 --integrator rk4 --out '" +
                         npy.string() + "'");
  assert_int_equal(bad.status, 2);
  assert_true(contains(bad.err, "option --integrator: must be erk or cvode, got 'rk4'"));
  const Result tol = run("run --scenario lab-heave-3.5hz --duration 2 --integrator erk --rtol 1 --out '" +
                         npy.string() + "'");
  assert_int_equal(tol.status, 2);
  assert_true(contains(tol.err, "--rtol"));
}

// road: the header, one row per 25 mm node from behind the last axle (s < 0, flat) to the
// scenario's farthest point, and the same bytes on a second run; exit 2 on bad usage, a
// non-road scenario or an unwritable --out.
static void road_writes_the_profile(void** state) {
  (void)state;
  const fs::path csv = g_dir / "road.csv", again = g_dir / "road2.csv";
  const Result r = run("road --scenario road-rough-iso-c --out '" + csv.string() + "'");
  print_message("%s", r.out.c_str());
  assert_int_equal(r.status, 0);
  std::smatch m;
  assert_true(std::regex_search(r.out, m, std::regex("nodes=([0-9]+) s_from_m=(-[0-9.]+) s_to_m=([0-9.]+)")));
  std::ifstream in(csv);
  std::string header, line, first, last;
  std::getline(in, header);
  assert_true(header == "s_m,z_L_m,z_R_m,slope_L,slope_R");
  long rows = 0;
  bool rough = false;
  while (std::getline(in, line)) {
    if (rows++ == 0) first = line;
    last = line;
    double s = 0, zl = 0;
    assert_true(std::sscanf(line.c_str(), "%lf,%lf", &s, &zl) == 2);
    rough = rough || std::fabs(zl) > 0.01;  // class C: rms ~ 13 mm over 0.02..3 cycles/m
  }
  assert_true(rough);
  assert_int_equal(rows, std::stol(m[1]));
  assert_true(first.rfind(std::string(m[2]) + ",0,0,0,0", 0) == 0);
  assert_true(last.rfind(std::string(m[3]) + ",", 0) == 0);
  // 40 mph for 30 s: 536.4 m (+ 10 ms and 1 m).
  ASSERT_NEAR(std::stod(m[3]), 40 * 0.44704 * 30.01 + 1.0, 0.03);
  assert_int_equal(run("road --scenario road-rough-iso-c --out '" + again.string() + "'").status, 0);
  assert_true(slurp(csv) == slurp(again));
  Result bad = run("road --scenario still --out '" + again.string() + "'");
  print_message("%s", bad.err.c_str());
  assert_int_equal(bad.status, 2);
  assert_true(contains(bad.err, "still.toml:input.kind: not a road scenario"));
  bad = run("road --scenario road-rough-iso-c --duration 2 --out '" + again.string() + "'");
  assert_int_equal(bad.status, 2);
  assert_true(contains(bad.err, "--duration"));
  bad = run("road --scenario road-rough-iso-c");
  assert_int_equal(bad.status, 2);
  assert_true(contains(bad.err, "--out"));
  bad = run("road --scenario road-rough-iso-c --out '" + (g_dir / "no" / "such" / "dir.csv").string() + "'");
  assert_int_equal(bad.status, 2);
  assert_true(contains(bad.err, "does not exist"));
  // Written as run writes its trace: ROAD.partial renamed on success (none left), and the
  // format by the name: CSV only, so a .npy is refused, not filled with CSV text.
  assert_false(fs::exists(csv.string() + ".partial"));
  const fs::path npy = g_dir / "road.npy";
  bad = run("road --scenario road-rough-iso-c --out '" + npy.string() + "'");
  print_message("%s", bad.err.c_str());
  assert_int_equal(bad.status, 2);
  assert_true(contains(bad.err, "option --out: " + npy.string() + ": road writes CSV only"));
  assert_false(fs::exists(npy) || fs::exists(npy.string() + ".partial"));
  // An isotropic component without its track width: FILE:KEY, exit 2 (road and run alike).
  const fs::path nowidth = g_dir / "nowidth.toml";
  std::ofstream(nowidth) << "name = \"x\"\nduration_s = 1.0\n[input]\nkind = \"road\"\n"
                            "tractor = \"tractor-class8\"\nspeed_mph = 40.0\n[[road.iso8608]]\n"
                            "class = \"C\"\nseed = 1\ntracks = \"isotropic\"\n"
                            "n_min_cycles_per_m = 0.02\nn_max_cycles_per_m = 3.0\n";
  for (const char* cmd : {"road", "run"}) {
    bad = run(std::string(cmd) + " --scenario '" + nowidth.string() + "' --out '" + again.string() + "'");
    print_message("%s", bad.err.c_str());
    assert_int_equal(bad.status, 2);
    assert_true(contains(bad.err, nowidth.string() + ":road.iso8608[0].track_width_m: missing key"));
  }
}

// --road-seed: 0 is the file's road, n > 0 a new realisation of the same spectrum (the same
// bytes for the same n, other bytes for another n; the slope RMS, which ~10^4 lines of a flat
// slope spectrum make stable to ~1 %, within 5 % of the file's), in run as in road; a
// scenario without an ISO component, or a seed that is not an integer 0..2^63-1, is bad input.
static void road_seed_reseeds_the_iso_components(void** state) {
  (void)state;
  auto profile = [](const std::string& seed_opt) {
    const fs::path csv = g_dir / ("seed" + seed_opt + ".csv");
    const Result r = run("road --scenario road-rough-iso-c " +
                         (seed_opt.empty() ? std::string() : "--road-seed " + seed_opt + " ") +
                         "--out '" + csv.string() + "'");
    assert_int_equal(r.status, 0);
    return slurp(csv);
  };
  auto slope_rms = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    double sum = 0.0;
    long n = 0;
    while (std::getline(in, line)) {
      double s = 0, zl = 0, zr = 0, gl = 0;
      assert_true(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &s, &zl, &zr, &gl) == 4);
      sum += gl * gl;
      ++n;
    }
    return std::sqrt(sum / static_cast<double>(n));
  };
  const std::string file = profile(""), zero = profile("0"), seven = profile("7");
  assert_true(zero == file);
  assert_true(profile("7") == seven);
  assert_true(seven != file);
  assert_true(profile("8") != seven);
  const double ratio = slope_rms(seven) / slope_rms(file);
  print_message("slope rms, road seed 7 / file: %.4f\n", ratio);
  assert_true(std::fabs(ratio - 1.0) < 0.05);
  const fs::path out = g_dir / "seeded.csv";
  assert_int_equal(run("run --scenario road-rough-iso-c --road-seed 7 --duration 0.1 --out '" +
                       out.string() + "'").status, 0);
  Result bad = run("run --scenario still --road-seed 7 --out '" + out.string() + "'");
  assert_int_equal(bad.status, 2);
  assert_true(contains(bad.err, "still.toml: a road seed needs an ISO 8608 road component"));
  for (const char* text : {"-1", "x", "1.5", "", "9223372036854775808"}) {
    bad = run(std::string("road --scenario road-rough-iso-c --road-seed '") + text + "' --out '" +
              out.string() + "'");
    assert_int_equal(bad.status, 2);
    assert_true(contains(bad.err, "option --road-seed: not an integer"));
  }
  assert_int_equal(run("road --scenario road-rough-iso-c --road-seed 9223372036854775807 --out '" +
                       out.string() + "'").status, 0);
}

static void bad_usage_and_bad_input_exit_2_naming_it(void** state) {
  (void)state;
  Result r = run("modes --bogus 1");
  assert_int_equal(r.status, 2);
  assert_true(contains(r.err, "--bogus"));
  r = run("modes --params no-such-set");
  assert_int_equal(r.status, 2);
  assert_true(contains(r.err, "no-such-set"));
  r = run("modes --damper mr --current-a 5");
  assert_int_equal(r.status, 2);
  assert_true(contains(r.err, "--current-a"));
  r = run("modes --current-a 1");
  assert_int_equal(r.status, 2);
  r = run("modes --damper soft");
  assert_int_equal(r.status, 2);
  assert_true(contains(r.err, "--damper"));
  r = run("run --scenario still");
  assert_int_equal(r.status, 2);
  assert_true(contains(r.err, "--out"));
  r = run("frobnicate");
  assert_int_equal(r.status, 2);
  // A bad value in a scenario file: FILE:KEY.
  const fs::path bad = g_dir / "bad.toml";
  std::ofstream(bad) << "name = \"x\"\nduration_s = 1.0\n[input]\nkind = \"sine\"\npattern = \"heave\"\n"
                        "frequency_hz = \"fast\"\namplitude_m = 0.001\n";
  r = run("run --scenario '" + bad.string() + "' --out '" + (g_dir / "x.csv").string() + "'");
  print_message("%s", r.err.c_str());
  assert_int_equal(r.status, 2);
  assert_true(contains(r.err, bad.string() + ":input.frequency_hz"));
  r = run("--help");
  assert_int_equal(r.status, 0);
  assert_true(contains(r.out, "usage: cabsusp-plant"));
  assert_true(contains(r.out, "cabsusp-plant road --scenario"));
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH-TO-cabsusp-plant\n", argv[0]);
    return 2;
  }
  g_exe = argv[1];
  g_dir = fs::temp_directory_path() / ("plant_cli_" + std::to_string(::getpid()));
  fs::create_directories(g_dir);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(modes_prints_one_line_per_mode),
      cmocka_unit_test(run_writes_the_trace),
      cmocka_unit_test(run_duration_and_solver_statistics),
      cmocka_unit_test(run_integrator_and_npy),
      cmocka_unit_test(road_writes_the_profile),
      cmocka_unit_test(road_seed_reseeds_the_iso_components),
      cmocka_unit_test(bad_usage_and_bad_input_exit_2_naming_it),
  };
  const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
  std::error_code ec;
  fs::remove_all(g_dir, ec);
  return rc;
}
