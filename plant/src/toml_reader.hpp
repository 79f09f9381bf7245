// SPDX-License-Identifier: Apache-2.0
// toml_reader.hpp (internal) — validated, key-by-key access to a TOML file with toml++.
//
// Every getter names "FILE:KEY" in its error. finish() rejects every key that no getter
// asked for, so a misspelt key is an error rather than a silently ignored value.
#ifndef CABSUSP_PLANT_TOML_READER_HPP
#define CABSUSP_PLANT_TOML_READER_HPP

#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <toml++/toml.h>

namespace cabsusp::plant::detail {

enum class Sign { any, positive, non_negative };

class TomlReader {
 public:
  explicit TomlReader(std::string path);  // parses; throws InputError on a syntax error

  // Required number (TOML float or integer) in [lo, hi] with the given sign rule.
  double number(const std::string& key, Sign sign, double lo, double hi);
  std::optional<double> optional_number(const std::string& key, Sign sign, double lo, double hi);
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi);
  std::optional<std::int64_t> optional_integer(const std::string& key, std::int64_t lo,
                                               std::int64_t hi);
  std::string string(const std::string& key, std::initializer_list<const char*> allowed);
  std::optional<std::string> optional_string(const std::string& key);
  bool boolean(const std::string& key);
  std::optional<bool> optional_boolean(const std::string& key);
  bool has(const std::string& key) const;
  // Number of tables in the array of tables [[key]] (0 if absent); their keys are then read
  // as "key[i].name" and checked by finish() like any other.
  std::size_t table_array(const std::string& key);

  // Throws on the first key nobody read.
  void finish() const;

  // A command-line override (cabsusp-hil run --speed-mph): KEY, a number the file has,
  // takes the value v before it is read, so it gets the file's checks; every error on KEY
  // then names `origin` (the option) instead of the file's line.
  void override_number(const std::string& key, double v, const std::string& origin);

  // FILE:KEY: what (line N); "option O: ..." when KEY is overridden. depends_on: the key
  // whose value this check follows from (input.speed_mph for a place on the road); when
  // that key is overridden the error ends "(with option O for depends_on)".
  [[noreturn]] void fail(const std::string& key, const std::string& what,
                         const std::string& depends_on = {}) const;
  const std::string& path() const { return path_; }

 private:
  toml::node_view<const toml::node> node(const std::string& key) const;
  double checked_number(const std::string& key, toml::node_view<const toml::node> n, Sign sign,
                        double lo, double hi);

  std::string path_;
  toml::table table_;
  std::set<std::string> used_;
  std::map<std::string, std::string> origins_;  // overridden key -> the option
};

}  // namespace cabsusp::plant::detail

#endif
