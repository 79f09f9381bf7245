// toml_reader.cpp — see toml_reader.hpp.
#include "toml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "cabsusp/plant/errors.hpp"

namespace cabsusp::plant::detail {

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void walk(const toml::table& t, const std::string& prefix, const std::set<std::string>& used,
          const std::string& path) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      if (sub->empty() && used.count(key) == 0) {
        throw InputError(path + ":" + key + ": unknown table");
      }
      walk(*sub, key, used, path);
    } else if (used.count(key) == 0) {
      throw InputError(path + ":" + key + ": unknown key (line " +
                       std::to_string(v.source().begin.line) + ")");
    } else if (const auto* arr = v.as_array(); arr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        walk(*arr->get(i)->as_table(), key + "[" + std::to_string(i) + "]", used, path);
      }
    }
  }
}

// TOML 1.0 allows bytes >= 0x80 only inside comments and strings (bare keys, numbers,
// dates, booleans and whitespace are ASCII), so this rejects no valid file. It runs before
// toml++ because toml++ 3.3.0 (Debian 12) reaches __builtin_unreachable() on U+00A1..U+049A
// and U+FB26..U+FEFE where it tests for whitespace (marzer/tomlplusplus#190, #295; fixed
// upstream by #305; reproducers in fuzz/regressions/toml_params): undefined behaviour on
// exactly the input that must get a clean error. Strings and comments are skipped by a
// small lexer; toml++ still validates their UTF-8 and everything else.
void reject_non_ascii_outside_strings(const std::string& doc, const std::string& path) {
  enum class In { code, comment, basic, literal, ml_basic, ml_literal };
  In in = In::code;
  long line = 1;
  std::size_t line_start = 0;
  const auto starts = [&doc](std::size_t i, const char* delim) { return doc.compare(i, 3, delim) == 0; };
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const auto c = static_cast<unsigned char>(doc[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      if (in != In::ml_basic && in != In::ml_literal) in = In::code;  // unterminated: toml++'s error
      continue;
    }
    switch (in) {
      case In::code:
        if (c >= 0x80U) {
          long column = 1;  // in characters: UTF-8 continuation bytes do not count
          for (std::size_t k = line_start; k < i; ++k) {
            if ((static_cast<unsigned char>(doc[k]) & 0xC0U) != 0x80U) ++column;
          }
          std::ostringstream os;
          os << path << ":" << line << ":" << column << ": non-ASCII byte 0x" << std::hex
             << std::uppercase << static_cast<unsigned>(c)
             << " outside a comment or a string (TOML allows none there)";
          throw InputError(os.str());
        }
        if (c == '#') {
          in = In::comment;
        } else if (c == '"') {
          in = starts(i, "\"\"\"") ? In::ml_basic : In::basic;
          if (in == In::ml_basic) i += 2;
        } else if (c == '\'') {
          in = starts(i, "\'\'\'") ? In::ml_literal : In::literal;
          if (in == In::ml_literal) i += 2;
        }
        break;
      case In::comment:
        break;
      case In::basic:
        if (c == '\\' && i + 1 < doc.size() && doc[i + 1] != '\n') {
          ++i;
        } else if (c == '"') {
          in = In::code;
        }
        break;
      case In::literal:
        if (c == '\'') in = In::code;
        break;
      case In::ml_basic:
      case In::ml_literal: {
        const char q = in == In::ml_basic ? '"' : '\'';
        if (in == In::ml_basic && c == '\\' && i + 1 < doc.size()) {
          if (doc[i + 1] == '\n') continue;  // line-ending backslash: the newline counts
          ++i;
        } else if (c == static_cast<unsigned char>(q) && starts(i, q == '"' ? "\"\"\"" : "\'\'\'")) {
          i += 2;
          // Up to two more quotes belong to the string ("""a"""" is a").
          for (int extra = 0; extra < 2 && i + 1 < doc.size() && doc[i + 1] == q; ++extra) ++i;
          in = In::code;
        }
        break;
      }
    }
  }
}

}  // namespace

TomlReader::TomlReader(std::string path) : path_(std::move(path)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw InputError(path_ + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path_ + ": cannot read file");
  const std::string doc = text.str();
  reject_non_ascii_outside_strings(doc, path_);
  try {
    table_ = toml::parse(doc, path_);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    const auto& b = e.source().begin;
    if (b.line == 0) {
      os << path_ << ": cannot read: " << e.description();
    } else {
      os << path_ << ":" << b.line << ":" << b.column << ": TOML syntax error: " << e.description();
    }
    throw InputError(os.str());
  }
}

void TomlReader::fail(const std::string& key, const std::string& what) const {
  std::string line;
  if (auto n = node(key); n && n.node()) {
    line = " (line " + std::to_string(n.node()->source().begin.line) + ")";
  }
  throw InputError(path_ + ":" + key + ": " + what + line);
}

toml::node_view<const toml::node> TomlReader::node(const std::string& key) const {
  return table_.at_path(key);
}

bool TomlReader::has(const std::string& key) const { return static_cast<bool>(node(key)); }

std::size_t TomlReader::table_array(const std::string& key) {
  auto n = node(key);
  if (!n) return 0;
  used_.insert(key);
  const auto* arr = n.as_array();
  if (!arr || !arr->is_array_of_tables() || arr->empty()) {
    fail(key, "expected an array of tables ([[" + key + "]])");
  }
  return arr->size();
}

double TomlReader::checked_number(const std::string& key, toml::node_view<const toml::node> n,
                                  Sign sign, double lo, double hi) {
  used_.insert(key);
  double v = 0.0;
  if (auto f = n.value_exact<double>()) {
    v = *f;
  } else if (auto i = n.value_exact<std::int64_t>()) {
    v = static_cast<double>(*i);
  } else {
    std::ostringstream os;
    os << "expected a number, got a " << n.type();
    fail(key, os.str());
  }
  if (!std::isfinite(v)) fail(key, "not a finite number");
  if (sign == Sign::positive && !(v > 0.0)) fail(key, "must be > 0 (wrong sign), got " + fmt(v));
  if (sign == Sign::non_negative && v < 0.0) fail(key, "must be >= 0 (wrong sign), got " + fmt(v));
  if (v < lo || v > hi) {
    fail(key, "out of range [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
  }
  return v;
}

double TomlReader::number(const std::string& key, Sign sign, double lo, double hi) {
  auto n = node(key);
  if (!n) fail(key, "missing key");
  return checked_number(key, n, sign, lo, hi);
}

std::optional<double> TomlReader::optional_number(const std::string& key, Sign sign, double lo,
                                                  double hi) {
  auto n = node(key);
  if (!n) return std::nullopt;
  return checked_number(key, n, sign, lo, hi);
}

std::int64_t TomlReader::integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
  auto v = optional_integer(key, lo, hi);
  if (!v) fail(key, "missing key");
  return *v;
}

std::optional<std::int64_t> TomlReader::optional_integer(const std::string& key, std::int64_t lo,
                                                         std::int64_t hi) {
  auto n = node(key);
  if (!n) return std::nullopt;
  used_.insert(key);
  auto i = n.value_exact<std::int64_t>();
  if (!i) fail(key, "expected an integer");
  if (*i < lo || *i > hi) {
    fail(key, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(*i));
  }
  return *i;
}

std::string TomlReader::string(const std::string& key, std::initializer_list<const char*> allowed) {
  auto v = optional_string(key);
  if (!v) fail(key, "missing key");
  if (allowed.size() == 0) return *v;
  std::string list;
  for (const char* a : allowed) {
    if (*v == a) return *v;
    list += list.empty() ? "" : "|";
    list += a;
  }
  fail(key, "must be one of " + list + ", got \"" + *v + "\"");
}

std::optional<std::string> TomlReader::optional_string(const std::string& key) {
  auto n = node(key);
  if (!n) return std::nullopt;
  used_.insert(key);
  auto s = n.value_exact<std::string>();
  if (!s) fail(key, "expected a string");
  return *s;
}

bool TomlReader::boolean(const std::string& key) {
  auto v = optional_boolean(key);
  if (!v) fail(key, "missing key");
  return *v;
}

std::optional<bool> TomlReader::optional_boolean(const std::string& key) {
  auto n = node(key);
  if (!n) return std::nullopt;
  used_.insert(key);
  auto b = n.value_exact<bool>();
  if (!b) fail(key, "expected true or false");
  return *b;
}

void TomlReader::finish() const { walk(table_, "", used_, path_); }

}  // namespace cabsusp::plant::detail
