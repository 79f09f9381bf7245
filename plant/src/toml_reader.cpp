// SPDX-License-Identifier: Apache-2.0
// toml_reader.cpp — see toml_reader.hpp.
#include "toml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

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

// Limits checked before toml++ sees a file. toml++ 3.3.0 recurses once per part of a
// dotted key or table header (and so does the reader's own walk()): a header of tens of
// thousands of parts overflows the stack. Nested arrays and inline tables toml++ caps
// itself; these caps bound the rest, far above any parameter or scenario file (a few kB,
// lines under 200 bytes, keys 3 levels deep, under 100 keys).
constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  // 1 MiB
constexpr std::size_t kMaxLineBytes = 4096;
constexpr int kMaxKeyDepth = 32;         // parts of a key from the root
constexpr long kMaxKeys = 10000;         // key/value pairs and table headers
constexpr std::size_t kMaxNesting = 32;  // arrays and inline tables inside each other

// A small lexer over the whole file, run before toml++. It finds the strings and comments
// (skipping a UTF-8 byte-order mark, as toml++ does), the keys and the table headers, and
// refuses
//  - a line longer than kMaxLineBytes, more than kMaxKeys keys, a key deeper than
//    kMaxKeyDepth parts (table header + dotted key + the keys of the inline tables around
//    it), arrays and inline tables nested deeper than kMaxNesting (the file size is
//    checked while reading);
//  - non-ASCII outside comments and strings. toml++ 3.3.0 (Debian 12) can reach
//    __builtin_unreachable() whenever it asks whether a non-ASCII character is whitespace
//    (is_non_ascii_horizontal_whitespace(); marzer/tomlplusplus#190, #295, fixed upstream
//    by #305; reproducers in fuzz/regressions/toml_params): undefined behaviour on input
//    that must get a clean error. It asks that of every character outside strings and
//    comments, and inside a multi-line basic string of the character after a backslash
//    and of those after a line-ending backslash. TOML 1.0 allows non-ASCII only in
//    comments and strings, so refusing it elsewhere refuses no valid file; the one valid
//    form refused is a non-ASCII character first after a line-ending backslash.
// Anything else malformed is left to toml++, which names it.
class Preflight {
 public:
  Preflight(const std::string& doc, const std::string& path) : doc_(doc), path_(path) {}

  void run() {
    std::size_t i = doc_.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    key_.start(false);
    for (; i < doc_.size(); ++i) {
      const auto c = byte(i);
      if (c == '\n') {
        new_line(i);
        if (in_ != In::ml_basic && in_ != In::ml_literal) in_ = In::code;  // unterminated: toml++'s error
        if (in_ == In::code && frames_.empty()) {  // a new top-level line: a key or a header
          key_.start(false);
          at_line_start_ = true;
        }
        continue;
      }
      switch (in_) {
        case In::code: i = code(i); break;
        case In::comment: break;
        case In::basic: i = basic(i); break;
        case In::literal:
          if (c == '\'') close(i, 1);
          break;
        case In::ml_basic: i = ml_basic(i); break;
        case In::ml_literal:
          if (c == '\'' && starts(i, "'''")) i = close(i, 3);
          break;
      }
    }
    check_line_length(doc_.size());
  }

 private:
  enum class In { code, comment, basic, literal, ml_basic, ml_literal };
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // The key being read (at a line start, after '{' or ',' in an inline table).
  struct Key {
    bool active = false;
    bool header = false;  // of a table header [a.b] or [[a.b]]
    int dots = 0;         // separators so far: parts = dots + 1
    void start(bool is_header) {
      active = true;
      header = is_header;
      dots = 0;
    }
    void stop() { active = header = false; }
  };
  struct Frame {
    bool inline_table;
    int depth;  // depth of the key whose value this array or inline table is
  };

  unsigned char byte(std::size_t i) const { return i < doc_.size() ? static_cast<unsigned char>(doc_[i]) : 0U; }
  bool starts(std::size_t i, const char* delim) const { return doc_.compare(i, 3, delim) == 0; }
  static bool blank(unsigned char b) { return b == ' ' || b == '\t' || b == '\r'; }

  long column(std::size_t i) const {  // in characters: UTF-8 continuation bytes do not count
    long col = 1;
    for (std::size_t k = line_start_; k < i; ++k) col += (byte(k) & 0xC0U) != 0x80U ? 1 : 0;
    return col;
  }

  [[noreturn]] void refuse(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line_) + ": " + what);
  }

  void check_line_length(std::size_t end) const {
    if (end - line_start_ > kMaxLineBytes) {
      refuse("line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    }
  }

  void new_line(std::size_t i) {
    check_line_length(i);
    ++line_;
    line_start_ = i + 1;
    closed_at_ = kNone;
  }

  int base_depth() const { return frames_.empty() ? table_depth_ : frames_.back().depth; }

  void check_depth(int depth) const {
    if (depth > kMaxKeyDepth) {
      refuse("key nested deeper than " + std::to_string(kMaxKeyDepth) +
             " levels (table header, dotted key and inline tables together)");
    }
  }

  void count_key() {
    if (++keys_ > kMaxKeys) refuse("more than " + std::to_string(kMaxKeys) + " keys");
  }

  // One character outside strings and comments.
  std::size_t code(std::size_t i) {
    const auto c = byte(i);
    if (c >= 0x80U) {
      reject(i, "outside a comment or a string (TOML allows none there)" +
                    (closed_at_ != kNone ? " (a string closed at column " + std::to_string(column(closed_at_)) +
                                               " of this line: check its quotes)"
                                         : std::string()));
    }
    const bool first = at_line_start_ && !blank(c);
    if (!blank(c)) at_line_start_ = false;
    if (c == '#') {
      in_ = In::comment;
    } else if (c == '"' || c == '\'') {  // a string: a value, or a quoted part of a key
      const bool multi = starts(i, c == '"' ? "\"\"\"" : "'''");
      in_ = c == '"' ? (multi ? In::ml_basic : In::basic) : (multi ? In::ml_literal : In::literal);
      return multi ? i + 2 : i;
    } else if (key_.active) {
      return key_char(i, c, first);
    } else {
      value_char(c);
    }
    return i;
  }

  std::size_t key_char(std::size_t i, unsigned char c, bool first) {
    if (first && c == '[' && frames_.empty()) {  // [table] or [[array of tables]]
      key_.start(true);
      return byte(i + 1) == '[' ? i + 1 : i;
    }
    if (c == '.') {
      ++key_.dots;
      check_depth((key_.header ? 0 : base_depth()) + key_.dots + 1);
    } else if (c == '=' && !key_.header) {
      value_depth_ = base_depth() + key_.dots + 1;
      check_depth(value_depth_);
      count_key();
      key_.stop();
    } else if (c == ']' && key_.header) {
      table_depth_ = key_.dots + 1;
      count_key();
      key_.stop();
      return byte(i + 1) == ']' ? i + 1 : i;
    }
    return i;  // bare-key characters, blanks, or what toml++ will call an error
  }

  void value_char(unsigned char c) {
    if (c == '[' || c == '{') {
      if (frames_.size() >= kMaxNesting) {
        refuse("arrays and inline tables nested deeper than " + std::to_string(kMaxNesting));
      }
      frames_.push_back(Frame{c == '{', value_depth_});
      if (c == '{') key_.start(false);
    } else if ((c == ']' || c == '}') && !frames_.empty()) {
      frames_.pop_back();
      if (!frames_.empty()) value_depth_ = frames_.back().depth;
    } else if (c == ',' && !frames_.empty() && frames_.back().inline_table) {
      key_.start(false);
    }
  }

  std::size_t basic(std::size_t i) {
    const auto c = byte(i);
    if (c == '\\' && byte(i + 1) != '\n') return i + 1;  // the escaped character is toml++'s to judge
    if (c == '"') close(i, 1);
    return i;
  }

  std::size_t ml_basic(std::size_t i) {
    const auto c = byte(i);
    if (c == '"' && starts(i, "\"\"\"")) return close(i, 3);
    if (c != '\\') return i;
    std::size_t k = i + 1;
    if (byte(k) >= 0x80U) reject(k, "right after a backslash in a multi-line string");
    const auto white = [](unsigned char b) { return b == ' ' || b == '\t' || b == '\r' || b == '\n'; };
    if (!white(byte(k))) return k;  // an ordinary escape
    // A line-ending backslash: toml++ tests each following character for whitespace.
    for (; k < doc_.size() && white(byte(k)); ++k) {
      if (byte(k) == '\n') new_line(k);
    }
    if (byte(k) >= 0x80U) {
      reject(k, "first after a line-ending backslash in a multi-line string (toml++ 3.3.0 "
                "cannot parse that safely: put an ASCII character first)");
    }
    return k - 1;
  }

  // The closing delimiter of length n at i, plus up to two more quotes that belong to a
  // multi-line string ("""a"""" is a"). Returns the index of its last byte.
  std::size_t close(std::size_t i, std::size_t n) {
    const auto q = byte(i);
    i += n - 1;
    for (int extra = 0; n == 3 && extra < 2 && byte(i + 1) == q; ++extra) ++i;
    in_ = In::code;
    closed_at_ = i;
    return i;
  }

  [[noreturn]] void reject(std::size_t i, const std::string& why) const {
    std::ostringstream os;
    os << path_ << ":" << line_ << ":" << column(i) << ": non-ASCII character ";
    const auto c = byte(i);
    const std::size_t len = c >= 0xF0U ? 4 : c >= 0xE0U ? 3 : c >= 0xC0U ? 2 : 0;
    unsigned long cp = len == 4 ? (c & 0x07U) : len == 3 ? (c & 0x0FU) : (c & 0x1FU);
    bool utf8 = len > 0 && i + len <= doc_.size();
    for (std::size_t k = 1; utf8 && k < len; ++k) {
      utf8 = (byte(i + k) & 0xC0U) == 0x80U;
      cp = (cp << 6) | (byte(i + k) & 0x3FU);
    }
    if (utf8) {
      os << "U+" << std::hex << std::uppercase << std::setw(4) << std::setfill('0') << cp;
    } else {
      os << "(byte 0x" << std::hex << std::uppercase << static_cast<unsigned>(c) << ", not UTF-8)";
    }
    os << " " << why;
    throw InputError(os.str());
  }

  const std::string& doc_;
  const std::string& path_;
  In in_ = In::code;
  long line_ = 1;
  std::size_t line_start_ = 0;
  std::size_t closed_at_ = kNone;  // where a string last closed on this line
  bool at_line_start_ = true;      // only blanks so far on this top-level line
  Key key_;
  int table_depth_ = 0;            // parts of the last table header
  int value_depth_ = 0;            // depth of the key whose value is being read
  long keys_ = 0;
  std::vector<Frame> frames_;      // open arrays and inline tables
};

}  // namespace

TomlReader::TomlReader(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  if (std::filesystem::exists(path_, ec) && !std::filesystem::is_regular_file(path_, ec)) {
    throw InputError(path_ + ": not a regular file");
  }
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw InputError(path_ + ": cannot open file");
  std::string doc;
  char chunk[4096];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    doc.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (doc.size() > kMaxFileBytes) {
      throw InputError(path_ + ": larger than " + std::to_string(kMaxFileBytes) +
                       " bytes (parameter and scenario files are a few kB)");
    }
  }
  if (in.bad()) throw InputError(path_ + ": cannot read file");
  Preflight(doc, path_).run();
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

void TomlReader::override_number(const std::string& key, double v, const std::string& origin) {
  const std::size_t dot = key.rfind('.');
  auto* parent = dot == std::string::npos ? &table_ : table_.at_path(key.substr(0, dot)).as_table();
  if (!parent || !node(key)) {
    fail(key, "missing key (" + origin + " only replaces a value the file gives: give " + key + " there)");
  }
  // A wrongly typed file value is the file's error, whatever replaces it.
  if (auto n = node(key); !n.is_floating_point() && !n.is_integer()) {
    std::ostringstream os;
    os << "expected a number, got a " << n.type() << " (before " << origin << " replaces it)";
    fail(key, os.str());
  }
  parent->insert_or_assign(key.substr(dot == std::string::npos ? 0 : dot + 1), v);
  origins_[key] = origin;
}

void TomlReader::fail(const std::string& key, const std::string& what,
                      const std::string& depends_on) const {
  if (const auto o = origins_.find(key); o != origins_.end()) {
    throw InputError("option " + o->second + ": " + what + " (it replaces " + path_ + ":" + key + ")");
  }
  std::string line;
  if (auto n = node(key); n && n.node()) {
    line = " (line " + std::to_string(n.node()->source().begin.line) + ")";
  }
  // A check that follows from an overridden value (a bump out of reach at a lower speed)
  // says which option set it; no other check does.
  std::string with;
  if (const auto o = origins_.find(depends_on); !depends_on.empty() && o != origins_.end()) {
    with = " (with option " + o->second + " for " + depends_on + ")";
  }
  throw InputError(path_ + ":" + key + ": " + what + line + with);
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
