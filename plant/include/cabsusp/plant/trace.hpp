// SPDX-License-Identifier: Apache-2.0
// trace.hpp — the plant's 1 kHz trace: columns defined here once (cabsusp-plant run and the
// HIL plant node write the same plant columns), as CSV or as a binary NumPy .npy file.
//
// Plant columns, in order:
//   t_s, d_L_m, d_R_m, vrel_L_mps, vrel_R_mps, a_L_mps2, a_R_mps2, i_L_A, i_R_A,
//   adc_llv, adc_rlv, adc_vrel_l, adc_vrel_r, adc_acc_l, adc_acc_r,
//   u_L_mps, u_R_mps, zdot_mps, rollrate_radps, pitchrate_radps, f_bump_L_N, f_bump_R_N,
//   f_damper_L_N, f_damper_R_N, dP_N, a_bpost_x_mps2, a_bpost_y_mps2, a_bpost_z_mps2
// A user of the writer may append its own columns (TraceColumn: a name and the number of
// decimals its CSV text has), one value per column per row.
//
// CSV: one header line of the names, one line per sample; t_s "%.3f", counts "%u", every
// other plant value "%.9g" (format_g9 below), an appended column fixed with its decimals
// (t_s and those by format_fixed below); all the same text as printf's.
// NPY (NumPy format 1.0): a structured array of shape (rows,), one little-endian float64
// field per column, named as in the CSV header, so np.load(F)["d_L_m"] is a column. Values
// are the doubles themselves (t_s is k/1000 exactly as the CSV text reads back; counts and
// appended columns are the numbers the CSV shows). The header's row count is rewritten after
// every write of rows, so the file is a valid .npy of the rows written so far at any time.
//
// The trace goes to PATH.partial and replaces PATH only on commit() (output_file.hpp): a
// run that fails or is stopped leaves an existing PATH as it was. Rows are buffered and
// written whole (auto_flush_bytes at a time, or at each flush()), so the partial file, even
// of a process killed without warning, ends with a complete row; a write that fails is cut
// back off the file (a .npy's header still counts the rows it holds). A device or a FIFO is
// written directly (output_file.hpp); a .npy needs a file it can seek in (not a FIFO).
#ifndef CABSUSP_PLANT_TRACE_HPP
#define CABSUSP_PLANT_TRACE_HPP

#include <string>
#include <vector>

#include "cabsusp/plant/output_file.hpp"
#include "cabsusp/plant/simulation.hpp"

namespace cabsusp::plant {

enum class TraceFormat { csv, npy };
// npy for a path ending in ".npy", csv for anything else.
TraceFormat trace_format_of(const std::string& path);
const char* trace_format_name(TraceFormat f);

// printf's "%.9g" (the C locale) of v into [first, last): the CSV text of a real column.
// Returns the end of the text, or nullptr if it does not fit (as std::to_chars, whose text
// it is; this one scales and rounds in extended precision and hands the few values within
// a rounding error of a half-way point, and exponents beyond +-17, to std::to_chars, which
// costs several times more per value).
char* format_g9(char* first, char* last, double v);

// printf's "%.Nf" of v, N = decimals (0 to 9; others go to std::to_chars): the text of t_s
// and of an appended column. The same scheme: the values within 1e-4 of a half-way point
// after scaling, and those of 1e15 and more scaled, by std::to_chars.
char* format_fixed(char* first, char* last, double v, int decimals);

struct TraceColumn {
  std::string name;
  int decimals = 0;  // CSV: fixed-point text with this many decimals (0: an integer)
};

class TraceWriter {
 public:
  static constexpr int kPlantColumns = 28;
  // Opens PATH.partial and buffers the header. InputError "PATH: what" if PATH cannot be
  // written (a directory, a missing directory, no permission). auto_flush_bytes: rows go out
  // once that many bytes are buffered (0: only at flush()).
  explicit TraceWriter(const std::string& path, TraceFormat format = TraceFormat::csv,
                       std::vector<TraceColumn> extra_columns = {},
                       std::size_t auto_flush_bytes = std::size_t{1} << 16);
  ~TraceWriter();  // not committed: what is buffered goes out (PATH.partial stays)
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  // One row: the present sample of sim, then extra[0 .. number of extra columns).
  void row(const Simulation& sim, const double* extra = nullptr);
  // Write out the buffered rows; RunError "PATH.partial: write error: why" if that fails.
  void flush();
  // Flush and rename PATH.partial to PATH (the run succeeded); RunError on failure.
  void commit();

  const std::string& path() const { return out_.path(); }
  const std::string& partial_path() const { return out_.partial_path(); }
  TraceFormat format() const { return format_; }
  long rows() const { return rows_; }
  std::size_t buffered() const { return out_.buffered(); }  // bytes not yet written out
  bool failed() const { return out_.failed(); }
  // Write nothing more: the file stays as it is (to end where another file ended).
  void stop() { out_.stop_at(out_.written()); }

 private:
  std::string npy_header(long rows) const;
  void row_csv(const Simulation& sim, const double* extra);
  void row_npy(const Simulation& sim, const double* extra);

  TraceFormat format_;
  std::vector<TraceColumn> extra_;
  std::vector<std::string> names_;  // every column, in order
  std::size_t auto_flush_bytes_;
  OutputFile out_;
  std::vector<double> values_;  // one row's values
  std::vector<char> line_;      // one CSV row's text
  long rows_ = 0;
  long rows_out_ = 0;   // rows handed to out_ (npy: the count in the file's header)
};

}  // namespace cabsusp::plant

#endif
