// SPDX-License-Identifier: Apache-2.0
// test_files.cpp — parameter and scenario files (plant/src/params.cpp, scenario_load.cpp):
// the shipped files load with Marcu's (2009) values; every kind of bad file is refused with
// the file and the key named.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cabsusp/plant/errors.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
namespace fs = std::filesystem;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  return plant_test::write_temp("plant_files", name, text);
}

using plant_test::read;
using plant_test::replace;

using plant_test::expect_error;

}  // namespace

static void shipped_parameter_sets_hold_table_3_2(void** state) {
  (void)state;
  const cp::Params b = plant_test::params("table-3.2");
  assert_string_equal(b.name.c_str(), "table-3.2");
  assert_true(b.mass_kg == 1702.0 && b.jx_kg_m2 == 4560.0 && b.jy_kg_m2 == 4600.0);
  assert_true(b.k_n_per_m[cp::FL] == 39100.0 && b.k_n_per_m[cp::FR] == 39100.0);
  assert_true(b.c_n_s_per_m[cp::FL] == 4993.0 && b.c_n_s_per_m[cp::FR] == 4993.0);
  assert_true(b.k_n_per_m[cp::RL] == 32967.0 && b.c_n_s_per_m[cp::RL] == 5972.0);
  assert_true(b.k_n_per_m[cp::RR] == 32957.0 && b.c_n_s_per_m[cp::RR] == 5630.0);
  const cp::Params n = plant_test::params("nominal");
  assert_true(n.mass_kg == 1534.0 && n.jy_kg_m2 == 4080.0 && n.c_n_s_per_m[cp::RL] == 8000.0 &&
              n.c_n_s_per_m[cp::FL] == 5000.0 && n.k_n_per_m[cp::RR] == 33000.0);
  const cp::Params l = plant_test::params("lab-3.5hz");
  for (int c = 0; c < 4; ++c) {
    assert_true(l.k_n_per_m[c] == 10.0 * b.k_n_per_m[c]);
    assert_true(l.c_n_s_per_m[c] == b.c_n_s_per_m[c]);
  }
  assert_true(l.mass_kg == b.mass_kg);
  // The front anti-roll bar (assumed, plant/MODEL.md): the same on the two road sets, none
  // on lab-3.5hz (its x10 springs alone are stiff in roll).
  assert_true(b.anti_roll_n_m_per_rad == 371000.0 && n.anti_roll_n_m_per_rad == 371000.0);
  assert_true(l.anti_roll_n_m_per_rad == 0.0);
}

static void shipped_scenarios_all_load(void** state) {
  (void)state;
  int count = 0;
  bool kinds[5] = {false, false, false, false, false};
  for (const auto& e : fs::directory_iterator(cp::data_dir() + "/scenarios")) {
    if (e.path().extension() != ".toml") continue;
    const cp::Scenario s = cp::load_scenario(e.path().string());
    kinds[static_cast<int>(s.kind)] = true;
    ++count;
  }
  print_message("%d scenario files\n", count);
  assert_true(count >= 4);
  assert_true(kinds[1] && kinds[2] && kinds[3]);  // sine, random, bump
  const cp::Scenario r = cp::load_scenario(cp::resolve_data_file("random-15hz", "scenarios"));
  assert_true(r.f_max_hz == 15.0);
  const cp::Scenario roll = cp::load_scenario(cp::resolve_data_file("lab-roll-3.5hz", "scenarios"));
  assert_true(roll.pattern == cp::Scenario::Pattern::roll && roll.frequency_hz == 3.5);
}

static void bad_parameter_files_name_the_key(void** state) {
  (void)state;
  const std::string good = read(cp::resolve_data_file("table-3.2", "params"));
  auto load = [](const std::string& p) { cp::load_params(p); };
  expect_error(load, write_temp("unknown.toml", replace(good, "k_left_n_per_m = 39100.0\n", "k_left_n_per_m = 39100.0\nk_frnt_n_per_m = 1.0\n")),
               "front.k_frnt_n_per_m", "unknown key");
  expect_error(load, write_temp("missing.toml", replace(good, "jx_kg_m2 = 4560.0\n", "")),
               "cab.jx_kg_m2", "missing key");
  expect_error(load, write_temp("sign.toml", replace(good, "c_left_n_s_per_m = 5972.0", "c_left_n_s_per_m = -5972.0")),
               "rear.c_left_n_s_per_m", "wrong sign");
  expect_error(load, write_temp("range.toml", replace(good, "mass_kg = 1702.0", "mass_kg = 1.702")),
               "cab.mass_kg", "out of range");
  expect_error(load, write_temp("type.toml", replace(good, "mass_kg = 1702.0", "mass_kg = \"heavy\"")),
               "cab.mass_kg", "expected a number");
  expect_error(load, write_temp("table.toml", good + "\n[extra]\nfoo_m = 1.0\n"), "extra.foo_m",
               "unknown key");
  expect_error(load, write_temp("zero.toml", replace(good, "v0_m_per_s = 0.015", "v0_m_per_s = 0.0")),
               "mr_damper.v0_m_per_s", "wrong sign");
  // The anti-roll bar key: required, >= 0 (0 = no bar), finite, at most 1e8 N m/rad.
  const std::string bar = "anti_roll_n_m_per_rad = 371000.0\n";
  expect_error(load, write_temp("bar_missing.toml", replace(good, bar, "")),
               "front.anti_roll_n_m_per_rad", "missing key");
  expect_error(load, write_temp("bar_sign.toml", replace(good, bar, "anti_roll_n_m_per_rad = -371000.0\n")),
               "front.anti_roll_n_m_per_rad", "wrong sign");
  expect_error(load, write_temp("bar_nan.toml", replace(good, bar, "anti_roll_n_m_per_rad = nan\n")),
               "front.anti_roll_n_m_per_rad", "not a finite number");
  expect_error(load, write_temp("bar_inf.toml", replace(good, bar, "anti_roll_n_m_per_rad = inf\n")),
               "front.anti_roll_n_m_per_rad", "not a finite number");
  expect_error(load, write_temp("bar_range.toml", replace(good, bar, "anti_roll_n_m_per_rad = 3.71e9\n")),
               "front.anti_roll_n_m_per_rad", "out of range");
  expect_error(load, write_temp("bar_place.toml", replace(good, bar, "") + "\n[rear_bar]\nanti_roll_n_m_per_rad = 1.0\n"),
               "front.anti_roll_n_m_per_rad", "missing key");
  cp::load_params(write_temp("bar_zero.toml", replace(good, bar, "anti_roll_n_m_per_rad = 0.0\n")));  // no bar: fine
  // Syntax error: file and line.
  const std::string bad = write_temp("syntax.toml", replace(good, "mass_kg = 1702.0", "mass_kg = = 1702.0"));
  expect_error(load, bad, "6:", "TOML syntax error");
  expect_error(load, (plant_test::temp_dir("plant_files") / "does-not-exist.toml").string(), "", "cannot open");
}

// Non-ASCII text is TOML only inside comments and strings; anywhere else, and where toml++
// 3.3.0 would test it for whitespace inside a multi-line string, the loader names file,
// line, column and character before toml++ sees it (toml++ has undefined behaviour there,
// fuzz/regressions/toml_params).
static void non_ascii_only_in_comments_and_strings(void** state) {
  (void)state;
  const std::string good = read(cp::resolve_data_file("table-3.2", "params"));
  auto load = [](const std::string& p) { cp::load_params(p); };
  const std::string commented = "# Kabine \u00a7 3.2 \u00b1 5 %, m\u00b2 \u2014 \uFC00\n" +
                                replace(good, "mass_kg = 1702.0", "mass_kg = 1702.0  # \u00a7\u00b7\u00e9");
  assert_true(cp::load_params(write_temp("na_comment.toml", commented)).mass_kg == 1702.0);
  assert_true(cp::load_params(write_temp("na_bom.toml", "\xEF\xBB\xBF" + good)).mass_kg == 1702.0);
  std::string crlf;
  for (const char c : commented) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  assert_true(cp::load_params(write_temp("na_crlf.toml", crlf)).mass_kg == 1702.0);
  expect_error(load, write_temp("na_crlf_bad.toml", replace(crlf, "mass_kg", "m\u00e4ss_kg")), "7:2", "U+00E4");
  expect_error(load, write_temp("na_first.toml", "\u00a7"), "1:1", "non-ASCII character U+00A7 outside");
  expect_error(load, write_temp("na_key.toml", replace(good, "mass_kg = 1702.0", "m\u00e4ss_kg = 1702.0")),
               "6:2", "U+00E4 outside a comment or a string");
  expect_error(load, write_temp("na_line.toml", "\n\uFC00a = 1\n"), "2:1", "U+FC00");
  expect_error(load, write_temp("na_utf8.toml", "a = 1 \xC3\n"), "1:7", "(byte 0xC3, not UTF-8)");
  expect_error(load, plant_test::temp_dir("plant_files").string(), "", "not a regular file");

  // Every string form, closed right before a non-ASCII character (rejected) or holding one
  // (accepted, value as TOML defines it).
  const std::string sine = read(cp::resolve_data_file("lab-heave-3.5hz", "scenarios"));
  const std::string name_line = "name = \"lab-heave-3.5hz\"";
  int n = 0;
  const auto file = [&](const std::string& value) {
    return write_temp("na_s" + std::to_string(++n) + ".toml", replace(sine, name_line, "name = " + value));
  };
  const auto name = [&](const std::string& value) { return cp::load_scenario(file(value + " # \u00a7")).name; };
  assert_true(name("\"Stra\u00dfe \\\" \u00a7\"") == "Stra\u00dfe \" \u00a7");
  assert_true(name("'\u00a7 # no comment'") == "\u00a7 # no comment");
  assert_true(name("\"\"\"\u00a7\n\"\"\"\"\"") == "\u00a7\n\"\"");  // """a"""" is a"
  assert_true(name("'''\u00a7'''''") == "\u00a7''");
  assert_true(name("\"\"\"x\\\n   y\u00a7\"\"\"") == "xy\u00a7");     // line-ending backslash
  auto load_s = [](const std::string& p) { cp::load_scenario(p); };
  const char* outside = "outside a comment or a string";
  expect_error(load_s, file("\"a\\\\\"\u00a7"), "3:13", outside);
  expect_error(load_s, file("'a'\u00a7"), "3:11", outside);
  expect_error(load_s, file("'''a'''''\u00a7"), "3:17", outside);
  expect_error(load_s, file("\"\"\"\u00e9\"\"\"\"\"\u00a7"), "3:17", outside);
  expect_error(load_s, file("'Driver's cab \u00a7'"), "3:22", "a string closed at column 15");
  expect_error(load_s, file("\"\"\"\\\u00a7\"\"\""), "3:12", "right after a backslash");
  expect_error(load_s, file("\"\"\"x\\  \u00a7\"\"\""), "3:15", "first after a line-ending backslash");
  expect_error(load_s, file("\"\"\"x\\\r\n   \u00a7\"\"\""), "4:4", "first after a line-ending backslash");
}

// --speed-mph / --sleeper-mass-kg: the value replaces the key before it is read, so the
// scenario equals that of the file with the value written in it; errors name the option.
static void scenario_overrides_replace_the_key(void** state) {
  (void)state;
  const std::string bump = cp::resolve_data_file("road-bump-35mph", "scenarios");
  const std::string heavy = cp::resolve_data_file("road-sleeper-heavy", "scenarios");
  cp::ScenarioOverrides ov;
  ov.speed_mph = 35.0;  // the file's
  assert_true(cp::load_scenario(bump, ov).road.speed_mps == cp::load_scenario(bump).road.speed_mps);
  ov.speed_mph = 42.5;
  const cp::Scenario fast = cp::load_scenario(bump, ov);
  const cp::Scenario file42 = cp::load_scenario(
      write_temp("s_speed.toml", replace(read(bump), "speed_mph = 35.0", "speed_mph = 42.5")));
  assert_true(fast.road.speed_mps == file42.road.speed_mps);
  assert_true(fast.road.speed_mps == 42.5 * 0.44704);  // 1 mph = 0.44704 m/s exactly
  assert_true(fast.road.bumps.size() == 1 && fast.road.bumps[0].at_m == 20.0);
  cp::ScenarioOverrides m;
  m.sleeper_mass_kg = -100.0;
  const cp::Scenario light = cp::load_scenario(heavy, m);
  assert_true(light.sleeper.mass_kg == -100.0);  // at the file's place
  assert_true(light.sleeper.x_m == -0.8 && light.sleeper.y_m == 0.2 && light.sleeper.z_m == 0.3);
  assert_true(light.road.speed_mps == 45.0 * 0.44704);

  const auto with = [](cp::ScenarioOverrides o) {
    return [o](const std::string& p) { cp::load_scenario(p, o); };
  };
  cp::ScenarioOverrides bad;
  bad.speed_mph = 90.5;
  expect_error(with(bad), bump, "input.speed_mph", "option --speed-mph: out of range [0, 90], got 90.5");
  bad.speed_mph = 1.0;  // 2.7 m in the file's 6 s: the bump at 20 m is out of reach
  expect_error(with(bad), bump, "road.bump[0].at_m", "(with option --speed-mph for input.speed_mph)");
  auto no_road = [&](const std::string& p) { cp::load_scenario(p, bad); };
  try {
    no_road(cp::resolve_data_file("lab-heave-3.5hz", "scenarios"));
    fail();
  } catch (const cp::InputError& e) {
    assert_non_null(std::strstr(e.what(), "option --speed-mph: "));
    assert_non_null(std::strstr(e.what(), "is a sine scenario (input.kind), not a road one"));
  }
  // A check that does not follow from the speed is the file's alone.
  cp::ScenarioOverrides v40;
  v40.speed_mph = 40.0;
  const std::string noisy =
      write_temp("s_noisy.toml", read(bump) + "\n[sensor]\nnoise_rms_mv = -1.0\nnoise_seed = 1\n");
  try {
    cp::load_scenario(noisy, v40);
    fail();
  } catch (const cp::InputError& e) {
    print_message("  %s\n", e.what());
    assert_non_null(std::strstr(e.what(), (noisy + ":sensor.noise_rms_mv: must be >= 0").c_str()));
    assert_null(std::strstr(e.what(), "--speed-mph"));
  }
  // Speed changes keep their to_mph: road-braking (55 mph, then to 15 mph) at 40 mph.
  const std::string braking = cp::resolve_data_file("road-braking", "scenarios");
  const cp::Scenario brake40 = cp::load_scenario(braking, v40);
  assert_true(brake40.road.speed_mps == 40.0 * 0.44704);
  assert_true(brake40.road.speed_changes.size() == 1);
  assert_true(brake40.road.speed_changes[0].to_mps == 15.0 * 0.44704);
  assert_true(brake40.road.speed_changes[0].start_s == 3.0);
  // The option replaces only a value the file has, and a wrongly typed one stays the file's.
  cp::ScenarioOverrides m80;
  m80.sleeper_mass_kg = 80.0;
  expect_error(with(m80),
               write_temp("s_nomass.toml", replace(read(heavy), "mass_kg = 120.0\n", "")),
               "sleeper.mass_kg", "missing key (--sleeper-mass-kg only replaces a value the file gives");
  const std::string typed = write_temp("s_typed.toml", replace(read(heavy), "mass_kg = 120.0", "mass_kg = \"120\""));
  expect_error(with(m80), typed, "sleeper.mass_kg", "expected a number, got a string");
  expect_error(with(m80), typed, "sleeper.mass_kg", "(line ");

  cp::ScenarioOverrides kg;
  kg.sleeper_mass_kg = -501.0;
  expect_error(with(kg), heavy, "sleeper.mass_kg", "option --sleeper-mass-kg: out of range [-500, 2000]");
  try {
    cp::load_scenario(bump, kg);
    fail();
  } catch (const cp::InputError& e) {
    assert_non_null(std::strstr(e.what(), "option --sleeper-mass-kg: "));
    assert_non_null(std::strstr(e.what(), "has no [sleeper] table"));
  }
}

static void bad_scenario_files_name_the_key(void** state) {
  (void)state;
  const std::string sine = read(cp::resolve_data_file("lab-heave-3.5hz", "scenarios"));
  auto load = [](const std::string& p) { cp::load_scenario(p); };
  expect_error(load, write_temp("s_kind.toml", replace(sine, "kind = \"sine\"", "kind = \"square\"")),
               "input.kind", "must be one of");
  expect_error(load, write_temp("s_missing.toml", replace(sine, "frequency_hz = 3.5\n", "")),
               "input.frequency_hz", "missing key");
  expect_error(load, write_temp("s_extra.toml", replace(sine, "frequency_hz = 3.5\n", "frequency_hz = 3.5\nseed = 3\n")),
               "input.seed", "unknown key");
  expect_error(load, write_temp("s_dur.toml", replace(sine, "duration_s = 20.0", "duration_s = -1.0")),
               "duration_s", "wrong sign");
  expect_error(load, write_temp("s_pat.toml", replace(sine, "pattern = \"heave\"", "pattern = \"pitch\"")),
               "input.pattern", "must be one of");
  const std::string rnd = read(cp::resolve_data_file("random-15hz", "scenarios"));
  expect_error(load, write_temp("s_band.toml", replace(rnd, "f_min_hz = 0.5", "f_min_hz = 20.0")),
               "input.f_max_hz", "must be above");
  expect_error(load, write_temp("s_seed.toml", replace(rnd, "seed = 20090101", "seed = 1.5")),
               "input.seed", "expected an integer");
  const std::string turn = read(cp::resolve_data_file("turn-left", "scenarios"));
  expect_error(load, write_temp("s_ramp.toml", replace(turn, "ramp_s = 1.0", "ramp_s = 0.0")),
               "lateral.ramp_s", "wrong sign");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(shipped_parameter_sets_hold_table_3_2),
      cmocka_unit_test(shipped_scenarios_all_load),
      cmocka_unit_test(bad_parameter_files_name_the_key),
      cmocka_unit_test(bad_scenario_files_name_the_key),
      cmocka_unit_test(scenario_overrides_replace_the_key),
      cmocka_unit_test(non_ascii_only_in_comments_and_strings),
  };
  const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
  std::error_code ec;
  fs::remove_all(plant_test::temp_dir("plant_files"), ec);
  return rc;
}
