// SPDX-License-Identifier: Apache-2.0
// trace.cpp — the plant's trace, CSV or .npy (trace.hpp).
#include "cabsusp/plant/trace.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "cabsusp/plant/errors.hpp"

namespace cabsusp::plant {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the .npy fields are written as '<f8'");

namespace {
constexpr const char* kPlantNames[TraceWriter::kPlantColumns] = {
    "t_s",          "d_L_m",          "d_R_m",          "vrel_L_mps",     "vrel_R_mps",
    "a_L_mps2",     "a_R_mps2",       "i_L_A",          "i_R_A",          "adc_llv",
    "adc_rlv",      "adc_vrel_l",     "adc_vrel_r",     "adc_acc_l",      "adc_acc_r",
    "u_L_mps",      "u_R_mps",        "zdot_mps",       "rollrate_radps", "pitchrate_radps",
    "f_bump_L_N",   "f_bump_R_N",     "f_damper_L_N",   "f_damper_R_N",   "dP_N",
    "a_bpost_x_mps2", "a_bpost_y_mps2", "a_bpost_z_mps2"};
constexpr int kFirstCount = 9;   // adc_llv .. adc_acc_r: integers
constexpr int kCounts = 6;
constexpr std::size_t kNpyPreamble = 10;  // magic (6), version (2), header length (2)
constexpr int kRowDigits = 19;            // room for any row count in the npy header

// The plant values of one sample, in column order.
void plant_values(const Simulation& sim, double* v) {
  const PlantSample& p = sim.sample();
  const ModelOutputs& o = p.phys;
  // The time as its CSV text ("%.3f") reads back: the nearest double to k/1000.
  v[0] = static_cast<double>(std::llround(p.t_s * 1000.0)) / 1000.0;
  v[1] = o.d_m[0];
  v[2] = o.d_m[1];
  v[3] = o.vrel_mps[0];
  v[4] = o.vrel_mps[1];
  v[5] = o.acc_mps2[0];
  v[6] = o.acc_mps2[1];
  v[7] = o.current_a[0];
  v[8] = o.current_a[1];
  for (int c = 0; c < kCounts; ++c) v[kFirstCount + c] = p.adc.counts[static_cast<std::size_t>(c)];
  v[15] = p.frame_velocity_mps[0];
  v[16] = p.frame_velocity_mps[1];
  v[17] = o.rdot[0];
  v[18] = o.rdot[1];
  v[19] = o.rdot[2];
  v[20] = o.bump_force_n[0];
  v[21] = o.bump_force_n[1];
  v[22] = o.damper_force_n[0];
  v[23] = o.damper_force_n[1];
  v[24] = sim.state()[Model::DP];
  v[25] = o.bpost_acc_mps2[0];
  v[26] = o.bpost_acc_mps2[1];
  v[27] = o.bpost_acc_mps2[2];
}
// 10^k, k = 0..27: exact in x87 extended precision (5^27 < 2^64).
constexpr long double kPow10[28] = {1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,
                                    1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L,
                                    1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L, 1e23L,
                                    1e24L, 1e25L, 1e26L, 1e27L};
static_assert(std::numeric_limits<long double>::digits >= 64, "format_g9 needs x87 extended precision");

// |v| 10^(8 - x) in extended precision: one rounding, relative error below 2^-64.
long double scaled(double a, int x) {
  const int k = 8 - x;
  return k >= 0 ? static_cast<long double>(a) * kPow10[k] : static_cast<long double>(a) / kPow10[-k];
}
}  // namespace

char* format_g9(char* first, char* last, double v) {
  constexpr int kRoom = 24;  // the longest text, "-1.23456789e-308", and then some
  const auto slow = [&]() -> char* {
    const std::to_chars_result r = std::to_chars(first, last, v, std::chars_format::general, 9);
    return r.ec == std::errc() ? r.ptr : nullptr;
  };
  if (!std::isfinite(v) || last - first < kRoom) return slow();
  char* p = first;
  if (std::signbit(v)) *p++ = '-';
  const double a = std::fabs(v);
  if (a == 0.0) {
    *p++ = '0';
    return p;
  }
  // x = floor(log10 a): estimated from the binary exponent (never above, at most one below),
  // then corrected so that the scaled value has nine digits before the point.
  std::uint64_t bits = 0;
  std::memcpy(&bits, &a, sizeof bits);
  const int e2 = static_cast<int>(bits >> 52) - 1023;  // a in [2^e2, 2^(e2+1)); subnormals: far out
  int x = (e2 * 78913) >> 18;  // floor(e2 log10 2), exact for |e2| < 2^11 (arithmetic shift)
  if (x < -19 || x > 16) return slow();
  long double s = scaled(a, x);
  if (s >= 1e9L) s = scaled(a, ++x);
  if (s < 1e8L || s >= 1e9L) return slow();
  // Round half to even, as printf does; the scaled value is within ~1e-10 of the exact
  // product, so only a fraction near one half is in doubt: that one goes to std::to_chars.
  auto d = static_cast<std::uint32_t>(s);  // s > 0: truncation is the floor
  const long double frac = s - static_cast<long double>(d);
  if (frac > 0.5L - 1e-6L && frac < 0.5L + 1e-6L) return slow();
  if (frac > 0.5L) ++d;
  if (d == 1000000000U) {  // rounded up to the next power of ten
    d = 100000000U;
    ++x;
  }
  char digits[9];
  for (int i = 8; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + d % 10U);
    d /= 10U;
  }
  int n = 9;  // significant digits left once trailing zeros are dropped (%g drops them)
  while (n > 1 && digits[n - 1] == '0') --n;
  if (x >= -4 && x < 9) {  // %g: fixed notation for exponents -4 .. precision - 1
    if (x >= 0) {
      for (int i = 0; i <= x; ++i) *p++ = digits[i];
      if (n > x + 1) {
        *p++ = '.';
        for (int i = x + 1; i < n; ++i) *p++ = digits[i];
      }
    } else {
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -x - 1; ++i) *p++ = '0';
      for (int i = 0; i < n; ++i) *p++ = digits[i];
    }
    return p;
  }
  *p++ = digits[0];
  if (n > 1) {
    *p++ = '.';
    for (int i = 1; i < n; ++i) *p++ = digits[i];
  }
  *p++ = 'e';
  *p++ = x < 0 ? '-' : '+';
  const int ax = x < 0 ? -x : x;
  if (ax >= 10) *p++ = static_cast<char>('0' + ax / 10);
  else *p++ = '0';
  *p++ = static_cast<char>('0' + ax % 10);
  return p;
}

char* format_fixed(char* first, char* last, double v, int decimals) {
  constexpr int kRoom = 40;  // sign, 15 digits before the point, the point, 9 after, and then some
  const auto slow = [&]() -> char* {
    const std::to_chars_result r = std::to_chars(first, last, v, std::chars_format::fixed, decimals);
    return r.ec == std::errc() ? r.ptr : nullptr;
  };
  if (!std::isfinite(v) || decimals < 0 || decimals > 9 || last - first < kRoom) return slow();
  const double a = std::fabs(v);
  const long double s = static_cast<long double>(a) * kPow10[decimals];
  // Below 1e15 the product's error (< 2^-64 relative) is under 1e-4: only a fraction that
  // close to one half is in doubt (printf rounds the exact value, half to even).
  if (!(s < 1e15L)) return slow();
  auto whole = static_cast<std::uint64_t>(s);
  const long double frac = s - static_cast<long double>(whole);
  if (frac > 0.5L - 1e-4L && frac < 0.5L + 1e-4L) return slow();
  if (frac > 0.5L) ++whole;
  char digits[20];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + whole % 10U);
    whole /= 10U;
  } while (whole != 0U || n <= decimals);  // at least one digit before the point
  char* p = first;
  if (std::signbit(v)) *p++ = '-';  // printf keeps the sign of a value that rounds to zero
  while (n > decimals) *p++ = digits[--n];
  if (decimals > 0) {
    *p++ = '.';
    while (n > 0) *p++ = digits[--n];
  }
  return p;
}

TraceFormat trace_format_of(const std::string& path) {
  const std::string ext = ".npy";
  return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0
             ? TraceFormat::npy
             : TraceFormat::csv;
}

const char* trace_format_name(TraceFormat f) { return f == TraceFormat::npy ? "npy" : "csv"; }

TraceWriter::TraceWriter(const std::string& path, TraceFormat format,
                         std::vector<TraceColumn> extra_columns, std::size_t auto_flush_bytes)
    : format_(format),
      extra_(std::move(extra_columns)),
      auto_flush_bytes_(auto_flush_bytes),
      out_(path, 0) {
  names_.assign(std::begin(kPlantNames), std::end(kPlantNames));
  for (const TraceColumn& c : extra_) {
    if (c.decimals < 0 || c.decimals > 9) {
      throw std::invalid_argument("TraceColumn " + c.name + ": decimals must be 0..9");
    }
    names_.push_back(c.name);
  }
  values_.resize(names_.size());
  // %.9g takes at most 16 characters; a longer text (a huge fixed-point extra) is refused.
  line_.resize(64 * (names_.size() + 1));
  if (format_ == TraceFormat::npy) {
    if (!out_.seekable()) {
      throw InputError(path + ": a .npy trace needs a file it can seek in (a FIFO is not)");
    }
    out_.write(npy_header(0));
  } else {
    std::string header;
    for (const std::string& n : names_) header += (header.empty() ? "" : ",") + n;
    header += '\n';
    out_.write(header);
  }
}

TraceWriter::~TraceWriter() {
  if (out_.committed()) return;
  try {
    flush();
  } catch (const std::exception&) {
    // Reported by the caller's own flush() if it made one; a destructor only tries.
  }
}

std::string TraceWriter::npy_header(long rows) const {
  // NumPy format 1.0: the dict, padded with spaces and ended by '\n' so the data starts on a
  // multiple of 64 bytes; the row count has room for kRowDigits digits, so its rewrite never
  // moves the data.
  std::string dict = "{'descr': [";
  for (std::size_t i = 0; i < names_.size(); ++i) dict += (i ? ", ('" : "('") + names_[i] + "', '<f8')";
  dict += "], 'fortran_order': False, 'shape': (" + std::to_string(rows) + ",), }";
  const std::size_t longest = dict.size() - std::to_string(rows).size() + kRowDigits + 1;  // + '\n'
  const std::size_t total = (kNpyPreamble + longest + 63) / 64 * 64;
  const std::size_t header_len = total - kNpyPreamble;
  if (header_len > 65535) {
    throw std::invalid_argument("TraceWriter: too many columns for a .npy 1.0 header");
  }
  dict.append(header_len - 1 - dict.size(), ' ');
  dict += '\n';
  std::string h("\x93NUMPY\x01\x00", 8);
  h += static_cast<char>(header_len & 0xFF);
  h += static_cast<char>(header_len >> 8);
  return h + dict;
}

void TraceWriter::row(const Simulation& sim, const double* extra) {
  if (!extra_.empty() && extra == nullptr) {
    throw std::invalid_argument("TraceWriter::row: no values for " + std::to_string(extra_.size()) +
                                " extra columns");
  }
  if (format_ == TraceFormat::npy) {
    row_npy(sim, extra);
  } else {
    row_csv(sim, extra);
  }
  ++rows_;
  if (auto_flush_bytes_ != 0 && out_.buffered() >= auto_flush_bytes_) flush();
}

void TraceWriter::row_npy(const Simulation& sim, const double* extra) {
  double* v = values_.data();
  plant_values(sim, v);
  if (!extra_.empty()) std::memcpy(v + kPlantColumns, extra, extra_.size() * sizeof(double));
  out_.write(reinterpret_cast<const char*>(v), values_.size() * sizeof(double));
}

void TraceWriter::row_csv(const Simulation& sim, const double* extra) {
  double* v = values_.data();
  plant_values(sim, v);
  char* p = line_.data();
  char* const end = p + line_.size();
  auto put = [&](std::to_chars_result r) {
    if (r.ec != std::errc() || r.ptr == end) {
      throw RunError(out_.partial_path() + ": row too long at t=" + std::to_string(v[0]) + " s");
    }
    p = r.ptr;
  };
  const auto put_fixed = [&](double x, int decimals) {
    char* const q = format_fixed(p, end, x, decimals);
    if (q == nullptr || q == end) put({end, std::errc::value_too_large});
    p = q;
  };
  put_fixed(sim.sample().t_s, 3);
  for (int c = 1; c < kPlantColumns; ++c) {
    *p++ = ',';
    if (c >= kFirstCount && c < kFirstCount + kCounts) {
      put(std::to_chars(p, end, static_cast<unsigned>(v[c])));
    } else {
      char* const q = format_g9(p, end, v[c]);
      if (q == nullptr || q == end) put({end, std::errc::value_too_large});
      p = q;
    }
  }
  for (std::size_t i = 0; i < extra_.size(); ++i) {
    *p++ = ',';
    put_fixed(extra[i], extra_[i].decimals);
  }
  *p++ = '\n';
  out_.write(line_.data(), static_cast<std::size_t>(p - line_.data()));  // one whole row
}

void TraceWriter::flush() {
  out_.flush();
  if (out_.failed()) return;  // the header keeps the count of the rows the file holds
  if (format_ == TraceFormat::npy && rows_out_ != rows_) {
    const std::string h = npy_header(rows_);
    out_.overwrite(0, h.data(), h.size());
  }
  rows_out_ = rows_;
}

void TraceWriter::commit() {
  flush();
  out_.commit();
}

}  // namespace cabsusp::plant
