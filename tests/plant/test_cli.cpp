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
    while (std::getline(in, line)) {
      assert_true(std::regex_match(line, re));
      ++n;
    }
    assert_true(n >= 3);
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
      cmocka_unit_test(bad_usage_and_bad_input_exit_2_naming_it),
  };
  const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
  std::error_code ec;
  fs::remove_all(g_dir, ec);
  return rc;
}
