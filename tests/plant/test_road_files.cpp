// SPDX-License-Identifier: Apache-2.0
// test_road_files.cpp — road scenario files and the tractor parameter file (scenario_load.cpp,
// tractor.cpp): every shipped road-*.toml, route.toml and route-events.toml loads and builds
// its inputs (route: roughness only; route-events: the events); bad
// files are refused naming FILE:KEY (also inside [[arrays of tables]] and the tractor file,
// its [frame_beaming] keys).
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
  return plant_test::write_temp("plant_road_files", name, text);
}

using plant_test::read;
using plant_test::replace;

void expect_error(const std::string& path, const std::string& key, const char* what) {
  plant_test::expect_error([](const std::string& p) { cp::load_scenario(p); }, path, key, what);
}

}  // namespace

static void shipped_road_scenarios_load_and_build(void** state) {
  (void)state;
  int count = 0;
  bool route = false, events = false;
  for (const auto& e : fs::directory_iterator(cp::data_dir() + "/scenarios")) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() != ".toml" ||
        (f.rfind("road-", 0) != 0 && f != "route.toml" && f != "route-events.toml"))
      continue;
    const cp::Scenario s = cp::load_scenario(e.path().string());
    assert_true(s.kind == cp::Scenario::Kind::road);
    assert_true(s.road.tractor.name == "tractor-class8");
    const cp::ScenarioInputs in(s);
    assert_true(in.frame_motion().size() >= static_cast<long>(s.duration_s / 1e-3));
    print_message("%-28s %5.1f s, %4.1f mph at t=0, %zu ISO, %zu bumps, %zu turns, %zu speed changes, %.0f m\n",
                  f.c_str(), s.duration_s, s.road.speed_mps / 0.44704, s.road.iso.size(), s.road.bumps.size(),
                  s.road.turns.size(), s.road.speed_changes.size(), in.distance_m(s.duration_s));
    // The road-* files' ISO components: coherent tracks 1.9 m apart (the tractor's 1.86 to
    // 2.06 m), open-ended up to where the file's speed profile reaches in duration_s.
    for (const cp::IsoRoad& r : s.road.iso) {
      assert_true(r.tracks == cp::IsoRoad::Tracks::isotropic && r.track_width_m == 1.9);
      if (f == "route.toml") continue;  // highway then secondary road: a finite first part
      assert_true(std::isinf(r.to_m) && !r.resolution_cycles_per_m);
      ASSERT_NEAR(r.road_end_m, in.distance_m(s.duration_s + 0.01) + 1.0, 1e-9);
    }
    if (f == "route.toml") {  // the calibrated roughness alone (plant/MODEL.md "Route calibration")
      route = true;
      assert_true(s.duration_s >= 60.0 && s.road.iso.size() >= 2);
      assert_true(s.road.turns.empty() && s.road.bumps.empty());
    }
    if (f == "route-events.toml") {
      events = true;
      assert_true(s.duration_s >= 60.0);
      assert_true(s.road.turns.size() >= 2 && s.road.bumps.size() >= 2 && !s.road.iso.empty());
      // City stop: standing still somewhere in the run.
      bool stopped = false;
      for (double t = 0.0; t < s.duration_s; t += 0.5) stopped = stopped || in.speed_mps(t) == 0.0;
      assert_true(stopped);
    }
    ++count;
  }
  assert_true(route && events);
  assert_true(count >= 12);
  const cp::Scenario b35 = cp::load_scenario(cp::resolve_data_file("road-bump-35mph", "scenarios"));
  const cp::Scenario b55 = cp::load_scenario(cp::resolve_data_file("road-bump-55mph", "scenarios"));
  ASSERT_NEAR(b35.road.speed_mps, 35.0 * 0.44704, 1e-12);
  ASSERT_NEAR(b55.road.speed_mps, 55.0 * 0.44704, 1e-12);
  const cp::Scenario tl = cp::load_scenario(cp::resolve_data_file("road-turn-left-25mph", "scenarios"));
  const cp::Scenario tr = cp::load_scenario(cp::resolve_data_file("road-turn-right-25mph", "scenarios"));
  assert_true(tl.road.turns.at(0).magnitude > 0.0 && tr.road.turns.at(0).magnitude < 0.0);
  const cp::Scenario lt = cp::load_scenario(cp::resolve_data_file("road-sleeper-light", "scenarios"));
  assert_true(lt.sleeper.mass_kg < 0.0);
}

static void bad_road_files_name_the_key(void** state) {
  (void)state;
  const std::string bump = read(cp::resolve_data_file("road-bump-35mph", "scenarios"));
  expect_error(write_temp("r_key.toml", replace(bump, "height_m = 0.06", "height_m = 0.06\nheigth_mm = 60.0")),
               "road.bump[0].heigth_mm", "unknown key");
  expect_error(write_temp("r_rename.toml", replace(bump, "height_m = 0.06", "heigth_m = 0.06")),
               "road.bump[0].height_m", "missing key");
  expect_error(write_temp("r_miss.toml", replace(bump, "length_m = 3.0\n", "")), "road.bump[0].length_m",
               "missing key");
  expect_error(write_temp("r_dur.toml", replace(bump, "duration_s = 6.0", "duration_s = 700.0")), "duration_s",
               "at most 600 s");
  expect_error(write_temp("r_speed.toml", replace(bump, "speed_mph = 35.0", "speed_mph = 350.0")),
               "input.speed_mph", "out of range");
  expect_error(write_temp("r_tracks.toml", replace(bump, "tracks = \"both\"", "tracks = \"middle\"")),
               "road.bump[0].tracks", "must be one of");
  expect_error(write_temp("r_tractor.toml", replace(bump, "tractor = \"tractor-class8\"", "tractor = \"no-such-tractor\"")),
               "input.tractor", "cannot open");
  expect_error(write_temp("r_table.toml", replace(bump, "[[road.bump]]", "[road.bump]")), "road.bump",
               "expected an array of tables");
  const std::string route = read(cp::resolve_data_file("route", "scenarios"));
  const std::string events = read(cp::resolve_data_file("route-events", "scenarios"));
  expect_error(write_temp("r_class.toml", replace(route, "class = \"C\"", "class = \"Z\"")),
               "road.iso8608[1].class", "must be one of");
  expect_error(write_temp("r_band.toml", replace(route, "n_max_cycles_per_m = 3.0", "n_max_cycles_per_m = 0.01")),
               "road.iso8608[0].n_max_cycles_per_m", "must be above");
  expect_error(write_temp("r_overlap.toml", replace(events, "start_s = 30.0", "start_s = 15.0")),
               "road.speed_change[1].start_s", "overlaps");
  expect_error(write_temp("r_turn.toml", replace(events, "direction = \"right\"", "direction = \"up\"")),
               "road.turn[1].direction", "must be one of");
  expect_error(write_temp("r_turnkey.toml", replace(events, "hold_s = 3.0", "hold_s = 3.0\nradius_m = 40.0")),
               "road.turn[0].radius_m", "unknown key");
  expect_error(write_temp("r_crown.toml", replace(route, "cross_slope_pct = 2.0", "cross_slope_pct = 20.0")),
               "road.crown.cross_slope_pct", "out of range");
  // The tractor file's own errors name the tractor file and its key (inside the scenario's).
  const std::string tractor = read(cp::resolve_data_file("tractor-class8", "params"));
  const std::string bad_tractor =
      write_temp("tractor-bad.toml", replace(tractor, "sprung_mass_kg = 12000.0", "sprung_mas_kg = 12000.0"));
  const std::string with_bad = write_temp(
      "r_badtractor.toml", replace(bump, "tractor = \"tractor-class8\"", "tractor = \"" + bad_tractor + "\""));
  expect_error(with_bad, "input.tractor", (bad_tractor + ":frame.sprung_mass_kg: missing key").c_str());
  const std::string order = write_temp("tractor-order.toml", replace(tractor, "x_m = -1.55", "x_m = 3.5"));
  expect_error(write_temp("r_order.toml", replace(bump, "tractor = \"tractor-class8\"", "tractor = \"" + order + "\"")),
               "input.tractor", (order + ":drive_axle_1.x_m: must be behind").c_str());
}

// [[road.iso8608]] tracks and track_width_m: "isotropic" needs a finite width in
// [0.5, 4] m, the other values refuse one; resolution_cycles_per_m is optional.
static void iso_track_keys(void** state) {
  (void)state;
  const std::string c = read(cp::resolve_data_file("road-rough-iso-c", "scenarios"));
  const std::string width = "track_width_m = 1.9";
  expect_error(write_temp("i_nowidth.toml", replace(c, width, "")), "road.iso8608[0].track_width_m", "missing key");
  expect_error(write_temp("i_wide.toml", replace(c, width, "track_width_m = 5.0")), "road.iso8608[0].track_width_m",
               "out of range");
  expect_error(write_temp("i_narrow.toml", replace(c, width, "track_width_m = 0.1")),
               "road.iso8608[0].track_width_m", "out of range");
  expect_error(write_temp("i_nan.toml", replace(c, width, "track_width_m = nan")), "road.iso8608[0].track_width_m",
               "not a finite number");
  expect_error(write_temp("i_text.toml", replace(c, width, "track_width_m = \"1.9\"")),
               "road.iso8608[0].track_width_m", "expected a number");
  const std::string indep = replace(c, "tracks = \"isotropic\"", "tracks = \"independent\"");
  expect_error(write_temp("i_indep.toml", indep), "road.iso8608[0].track_width_m", "only with tracks = \"isotropic\"");
  expect_error(write_temp("i_ident.toml", replace(c, "tracks = \"isotropic\"", "tracks = \"identical\"")),
               "road.iso8608[0].track_width_m", "only with tracks = \"isotropic\"");
  expect_error(write_temp("i_kind.toml", replace(c, "tracks = \"isotropic\"", "tracks = \"diagonal\"")),
               "road.iso8608[0].tracks", "must be one of");
  expect_error(write_temp("i_res.toml", replace(c, width, width + "\nresolution_cycles_per_m = 1e-5")),
               "road.iso8608[0].resolution_cycles_per_m", "out of range");
  const cp::Scenario ind = cp::load_scenario(write_temp("i_ok.toml", replace(indep, width, "")));
  assert_true(ind.road.iso.at(0).tracks == cp::IsoRoad::Tracks::independent);
  const cp::Scenario res = cp::load_scenario(write_temp("i_res_ok.toml", replace(c, width, width + "\nresolution_cycles_per_m = 0.002")));
  assert_true(res.road.iso.at(0).resolution_cycles_per_m == 0.002);
  // An explicit to_m: kept (the taper ends there); the generated end is still the road's.
  const cp::Scenario to = cp::load_scenario(write_temp("i_to.toml", replace(c, width, width + "\nto_m = 300.0")));
  assert_true(to.road.iso.at(0).to_m == 300.0);
  ASSERT_NEAR(to.road.iso.at(0).road_end_m, 40.0 * 0.44704 * 30.01 + 1.0, 1e-9);
}

// [frame_beaming]: every key required, finite, in its range; the frame ends enclose the
// axles and the cab mounts. Errors name the tractor file and the key.
static void bad_frame_beaming_keys_name_the_key(void** state) {
  (void)state;
  const std::string good = read(cp::resolve_data_file("tractor-class8", "params"));
  auto expect = [](const std::string& path, const std::string& key, const char* what) {
    plant_test::expect_error([](const std::string& f) { cp::load_tractor_params(f); }, path, key, what);
  };
  struct Key {
    const char* line;  // as in the shipped file
    const char* key;
    const char* out_of_range;
    const char* wrong_sign;  // nullptr: any sign allowed
  };
  const Key keys[] = {
      {"frequency_hz = 7.0", "frequency_hz", "frequency_hz = 44.0", "frequency_hz = -7.0"},  // rad/s for Hz
      {"damping_ratio = 0.05", "damping_ratio", "damping_ratio = 5.0", "damping_ratio = -0.05"},  // percent
      {"modal_mass_kg = 12000.0", "modal_mass_kg", "modal_mass_kg = 12.0", "modal_mass_kg = -12000.0"},  // tonnes
      {"front_end_x_m = 4.2", "front_end_x_m", "front_end_x_m = 4200.0", nullptr},  // mm
      {"rear_end_x_m = -3.6", "rear_end_x_m", "rear_end_x_m = -3600.0", nullptr},
  };
  for (const Key& k : keys) {
    const std::string key = std::string("frame_beaming.") + k.key;
    const std::string tag = std::string("fb_") + k.key;
    expect(write_temp(tag + "_miss.toml", replace(good, k.line, "")), key, "missing key");
    expect(write_temp(tag + "_range.toml", replace(good, k.line, k.out_of_range)), key, "out of range");
    expect(write_temp(tag + "_nan.toml", replace(good, k.line, std::string(k.key) + " = nan")), key,
           "not a finite number");
    expect(write_temp(tag + "_text.toml", replace(good, k.line, std::string(k.key) + " = \"7\"")), key,
           "expected a number");
    if (k.wrong_sign) expect(write_temp(tag + "_sign.toml", replace(good, k.line, k.wrong_sign)), key, "wrong sign");
  }
  expect(write_temp("fb_typo.toml", replace(good, "\n[frame_beaming]\n", "\n[frame_beaming]\nfrequency_rad_s = 44.0\n")),
         "frame_beaming.frequency_rad_s", "unknown key");
  // The ends: ahead of the steer axle (x 3.09), behind drive axle 2 (x -2.87), the cab mounts
  // (x 2.7 and 0.1) between them.
  expect(write_temp("fb_front.toml", replace(good, "front_end_x_m = 4.2", "front_end_x_m = 3.0")),
         "frame_beaming.front_end_x_m", "must be ahead of the steer axle");
  expect(write_temp("fb_rear.toml", replace(good, "rear_end_x_m = -3.6", "rear_end_x_m = -2.5")),
         "frame_beaming.rear_end_x_m", "must be behind drive axle 2");
  expect(write_temp("fb_mount_front.toml", replace(good, "front_x_m = 2.7", "front_x_m = 4.5")),
         "cab_mounts.front_x_m", "must be on the frame");
  expect(write_temp("fb_mount_rear.toml", replace(good, "rear_x_m = 0.1", "rear_x_m = -3.7")),
         "cab_mounts.rear_x_m", "must be on the frame");
  cp::load_tractor_params(write_temp("fb_zeta0.toml", replace(good, "damping_ratio = 0.05", "damping_ratio = 0.0")));
}

static void tractor_file_holds_its_values(void** state) {
  (void)state;
  const cp::TractorParams t = cp::load_tractor_params(cp::resolve_data_file("tractor-class8", "params"));
  assert_true(t.sprung_mass_kg == 12000.0 && t.axles[0].x_m == 3.09 && t.axles[1].x_m == -1.55 &&
              t.axles[2].x_m == -2.87);
  assert_true(t.axles[1].k_tire_n_per_m == 1.8e6 && t.axles[0].k_spring_n_per_m == 230000.0);
  ASSERT_NEAR(t.axle_offset_m(1), 4.64, 1e-12);
  ASSERT_NEAR(t.cab_front_x_m - t.cab_rear_x_m, 2.6, 1e-12);  // = cab l_front + l_rear
  assert_true(t.beaming.frequency_hz == 7.0 && t.beaming.damping_ratio == 0.05 &&
              t.beaming.modal_mass_kg == 12000.0 && t.beaming.front_end_x_m == 4.2 &&
              t.beaming.rear_end_x_m == -3.6);
}

// Events that can never happen in the scenario are refused, naming the key: anything that
// starts at or after duration_s, anything on the road past the distance the steer axle
// covers (35 mph for 6 s: 93.88 m), a road scenario whose tractor never moves. Just inside
// is accepted.
static void impossible_events_are_refused(void** state) {
  (void)state;
  const double covered_m = 35.0 * 0.44704 * 6.0;  // 93.8784 m
  const std::string bump = read(cp::resolve_data_file("road-bump-35mph", "scenarios"));
  expect_error(write_temp("e_at.toml", replace(bump, "at_m = 20.0", "at_m = 94.0")), "road.bump[0].at_m",
               "never reached");
  expect_error(write_temp("e_at2.toml", replace(bump, "at_m = 20.0", "at_m = 5000.0")), "road.bump[0].at_m",
               "the tractor covers 93.8784 m");
  assert_true(cp::load_scenario(write_temp("e_at_ok.toml", replace(bump, "at_m = 20.0", "at_m = 93.8"))).road.bumps[0].at_m <
              covered_m);
  expect_error(write_temp("e_0mph.toml", replace(bump, "speed_mph = 35.0", "speed_mph = 0.0")), "input.speed_mph",
               "never moves");
  const std::string stopped_then_go = replace(bump, "speed_mph = 35.0",
                                              "speed_mph = 0.0\n[[road.speed_change]]\nstart_s = 1.0\n"
                                              "duration_s = 2.0\nto_mph = 35.0");
  expect_error(write_temp("e_0mph_late.toml", replace(stopped_then_go, "at_m = 20.0", "at_m = 80.0")),
               "road.bump[0].at_m", "never reached");  // 0 for 1 s, 35 mph from 3 s: 62.6 m
  assert_true(cp::load_scenario(write_temp("e_0mph_go.toml", stopped_then_go)).road.speed_mps == 0.0);
  const std::string route = read(cp::resolve_data_file("route", "scenarios"));
  const std::string events = read(cp::resolve_data_file("route-events", "scenarios"));
  expect_error(write_temp("e_change.toml", replace(events, "start_s = 70.0", "start_s = 95.0")),
               "road.speed_change[3].start_s", "at or after the end of the scenario");
  expect_error(write_temp("e_turn.toml", replace(events, "start_s = 48.0", "start_s = 95.0")),
               "road.turn[1].start_s", "never happens");
  expect_error(write_temp("e_iso.toml", replace(route, "from_m = 680.0", "from_m = 99999.0")),
               "road.iso8608[1].from_m", "never reached");
  expect_error(write_temp("e_crown.toml", replace(route, "start_m = 100.0", "start_m = 5000.0")),
               "road.crown.start_m", "never reached");
  const std::string rear = read(cp::resolve_data_file("bump-rear", "scenarios"));
  expect_error(write_temp("e_bump.toml", replace(rear, "start_s = 0.5", "start_s = 100.0")), "input.start_s",
               "starts at 100 s, at or after the end of the scenario (duration_s = 5 s)");
  expect_error(write_temp("e_bump_r.toml", replace(rear, "right_delay_s = 0.0", "right_delay_s = 4.5")),
               "input.right_delay_s", "never happens");
  assert_true(cp::load_scenario(write_temp("e_bump_ok.toml", replace(rear, "start_s = 0.5", "start_s = 4.95"))).bump_start_s ==
              4.95);
  const std::string turn = read(cp::resolve_data_file("turn-left", "scenarios"));
  expect_error(write_temp("e_lat.toml", replace(turn, "start_s = 1.0", "start_s = 10.0")), "lateral.start_s",
               "never happens");
  const std::string brake = read(cp::resolve_data_file("braking", "scenarios"));
  expect_error(write_temp("e_brake.toml", replace(brake, "start_s = 1.0", "start_s = 1e4")), "braking.start_s",
               "never happens");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(shipped_road_scenarios_load_and_build),
      cmocka_unit_test(bad_road_files_name_the_key),
      cmocka_unit_test(iso_track_keys),
      cmocka_unit_test(bad_frame_beaming_keys_name_the_key),
      cmocka_unit_test(tractor_file_holds_its_values),
      cmocka_unit_test(impossible_events_are_refused),
  };
  const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
  std::error_code ec;
  fs::remove_all(plant_test::temp_dir("plant_road_files"), ec);
  return rc;
}
