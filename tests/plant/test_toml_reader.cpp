// SPDX-License-Identifier: Apache-2.0
// test_toml_reader.cpp — the limits the TOML reader (plant/src/toml_reader.cpp) checks
// before toml++ parses a file: file size, line length, key depth (table headers, dotted
// keys, inline tables), key count and nesting. Each absurd file is refused with FILE:LINE
// and what is wrong (toml++ 3.3.0 overflows its stack on a header of ~40 000 parts); files
// just inside every limit get past it to the reader's own checks.
#include <string>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/tractor.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  return plant_test::write_temp("plant_toml_reader", name, text);
}

// "p0.p1....p(n-1)"
std::string dotted(int n, const char* stem = "p") {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? "." : "") + std::string(stem) + std::to_string(i);
  return s;
}

// The message of the InputError load(path) throws ("" if none).
template <typename Load>
std::string error_of(Load load, const std::string& path) {
  try {
    load(path);
  } catch (const cp::InputError& e) {
    print_message("  %s\n", e.what());
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

void params(const std::string& p) { cp::load_params(p); }
void scenario(const std::string& p) { cp::load_scenario(p); }
void tractor(const std::string& p) { cp::load_tractor_params(p); }

}  // namespace

// The crash: a table header or a dotted key of tens of thousands of parts (340 kB on one
// line). Refused by every loader, naming the file and line, without reaching toml++.
static void headers_and_dotted_keys_of_absurd_depth_are_refused(void** state) {
  (void)state;
  for (const std::string& text : {"[" + dotted(40000) + "]\n", "# ok\n" + dotted(40000) + " = 1\n",
                                  "[[" + dotted(20000) + "]]\n"}) {
    const std::string path = write_temp("deep.toml", text);
    for (void (*load)(const std::string&) : {params, scenario}) {
      const std::string e = error_of(load, path);
      assert_true(has(e, path + ":") && has(e, "deeper than 32 levels"));
    }
    assert_true(has(error_of(tractor, path), "deeper than 32 levels"));
  }
  // Through a scenario's tractor file: the scenario names its key and the tractor file.
  const std::string deep_tractor = write_temp("deep_tractor.toml", "[" + dotted(40000) + "]\n");
  const std::string road = plant_test::replace(
      plant_test::read(cp::resolve_data_file("road-bump-35mph", "scenarios")),
      "tractor = \"tractor-class8\"", "tractor = \"" + deep_tractor + "\"");
  const std::string e = error_of(scenario, write_temp("road_deep.toml", road));
  assert_true(has(e, ":input.tractor: bad tractor file: " + deep_tractor + ":1: key nested deeper"));
}

// Depth counts from the root: header parts + dotted key parts + the keys of enclosing
// inline tables; 32 is accepted (the reader then names the unknown key), 33 is not.
static void key_depth_counts_headers_dotted_keys_and_inline_tables(void** state) {
  (void)state;
  struct Case {
    std::string text;
    long line;  // 0: within the limit
  };
  const Case cases[] = {
      {"name = \"x\"\n" + dotted(32) + " = 1\n", 0},
      {"name = \"x\"\n" + dotted(33) + " = 1\n", 2},
      {"[" + dotted(20) + "]\n" + dotted(12, "k") + " = 1\n", 0},
      {"[" + dotted(20) + "]\n" + dotted(13, "k") + " = 1\n", 2},
      {"[" + dotted(33) + "]\n", 1},
      {"a = {" + dotted(31, "k") + " = 1}\n", 0},
      {"a = {" + dotted(32, "k") + " = 1}\n", 1},
      {"a = {b = {" + dotted(30, "k") + " = 2}, c = 3}\n", 0},
      {"a = {b = {" + dotted(31, "k") + " = 2}, c = 3}\n", 1},
      {"[t]\na = [\n  {b.c = 1},\n  {" + dotted(30, "k") + " = 1},\n]\n", 0},
      {"[t]\na = [\n  {b.c = 1},\n  {" + dotted(31, "k") + " = 1},\n]\n", 4},
      {"[" + dotted(32) + "]\nk = 1\n", 2},
      // dots that are not key separators: quoted keys, strings, floats, comments
      {"\"" + dotted(200) + "\" = 1\n", 0},
      {"a = \"" + dotted(200) + "\"\n", 0},
      {"a = '''\n" + dotted(200) + "\n'''\n", 0},
      {"a = [1.5, 2.5, 3.5, 1979-05-27T07:32:00.999Z]\n", 0},
      {"# " + dotted(200) + "\n", 0},
      {"a.'" + dotted(100) + "'.\"" + dotted(100) + "\" = 1\n", 0},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string path = write_temp("depth" + std::to_string(++n) + ".toml", c.text);
    const std::string e = error_of(params, path);
    if (c.line == 0) {
      assert_false(has(e, "deeper than"));
      assert_false(e.empty());  // a missing or unknown key: the reader's own check
    } else {
      assert_true(has(e, path + ":" + std::to_string(c.line) + ": key nested deeper than 32"));
    }
  }
}

static void file_size_line_length_key_count_and_nesting_are_capped(void** state) {
  (void)state;
  // 1 MiB of short comment lines passes the size cap, one byte more does not.
  std::string big;
  while (big.size() + 64 <= (std::size_t{1} << 20)) big += "#" + std::string(62, 'x') + "\n";
  const std::string just = write_temp("size_ok.toml", big);
  assert_false(has(error_of(params, just), "larger than"));
  big += std::string((std::size_t{1} << 20) - big.size(), '#') + "\n";
  const std::string over = write_temp("size_over.toml", big);
  assert_true(has(error_of(params, over), over + ": larger than 1048576 bytes"));

  // A line of 4096 bytes (newline not counted) is fine, 4097 is not: in a comment, a
  // string, a multi-line string, the last line without its newline.
  assert_false(has(error_of(params, write_temp("line_ok.toml", "#" + std::string(4095, 'x') + "\n")), "longer"));
  for (const std::string& text :
       {"name = \"x\"\n#" + std::string(4096, 'x') + "\n", "name = \"x\"\na = \"" + std::string(4095, 'x') + "\"\n",
        "name = \"x\"\na = \"\"\"\n" + std::string(4097, 'x') + "\n\"\"\"\n", "name = \"x\"\n#" + std::string(4096, 'x')}) {
    const std::string path = write_temp("line.toml", text);
    const std::string e = error_of(params, path);
    assert_true(has(e, path + ":") && has(e, ": line longer than 4096 bytes"));
  }
  const std::string crlong = write_temp("line_ml.toml", "a = \"\"\"\n" + std::string(4097, 'x') + "\n\"\"\"\n");
  assert_true(has(error_of(params, crlong), crlong + ":2: line longer than 4096 bytes"));

  // 10 000 keys (key/value pairs and headers) pass, 10 001 do not.
  std::string keys;
  for (int i = 0; i < 9999; ++i) keys += "k" + std::to_string(i) + " = 1\n";
  keys += "[t]\n";
  assert_false(has(error_of(params, write_temp("keys_ok.toml", keys)), "more than"));
  const std::string many = write_temp("keys_over.toml", keys + "x = {y = 1}\n");
  assert_true(has(error_of(params, many), many + ":10001: more than 10000 keys"));

  // Arrays and inline tables: 32 inside each other pass, 33 do not.
  const auto nest = [](int n) { return "a = " + std::string(n, '[') + "1" + std::string(n, ']') + "\n"; };
  assert_false(has(error_of(params, write_temp("nest_ok.toml", nest(32))), "nested deeper"));
  const std::string deep = write_temp("nest_over.toml", nest(33));
  assert_true(has(error_of(params, deep), deep + ":1: arrays and inline tables nested deeper than 32"));
}

// The shipped files are far inside every limit.
static void shipped_files_pass(void** state) {
  (void)state;
  for (const char* p : {"table-3.2", "nominal", "lab-3.5hz"}) {
    assert_true(cp::load_params(cp::resolve_data_file(p, "params")).mass_kg > 0.0);
  }
  assert_true(cp::load_tractor_params(cp::resolve_data_file("tractor-class8", "params")).sprung_mass_kg > 0.0);
  for (const char* s : {"route", "road-crowned", "random-15hz", "turn-left", "sleeper-heavy"}) {
    assert_true(cp::load_scenario(cp::resolve_data_file(s, "scenarios")).duration_s > 0.0);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(headers_and_dotted_keys_of_absurd_depth_are_refused),
      cmocka_unit_test(key_depth_counts_headers_dotted_keys_and_inline_tables),
      cmocka_unit_test(file_size_line_length_key_count_and_nesting_are_capped),
      cmocka_unit_test(shipped_files_pass),
  };
  const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
  std::error_code ec;
  std::filesystem::remove_all(plant_test::temp_dir("plant_toml_reader"), ec);
  return rc;
}
