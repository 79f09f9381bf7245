// trace.hpp — the plant's 1 kHz CSV trace: one header, one row per sample, columns defined
// here once (cabsusp-plant run and the HIL plant node write the same plant columns).
//
// Plant columns, in order:
//   t_s, d_L_m, d_R_m, vrel_L_mps, vrel_R_mps, a_L_mps2, a_R_mps2, i_L_A, i_R_A,
//   adc_llv, adc_rlv, adc_vrel_l, adc_vrel_r, adc_acc_l, adc_acc_r,
//   u_L_mps, u_R_mps, zdot_mps, rollrate_radps, pitchrate_radps, f_bump_L_N, f_bump_R_N,
//   f_damper_L_N, f_damper_R_N, dP_N, a_bpost_x_mps2, a_bpost_y_mps2, a_bpost_z_mps2
// t_s "%.3f", counts "%u", every other value "%.9g". A user of the writer may append its own
// columns (names given at construction, values already formatted, one per name per row).
// The trace goes to PATH.partial and replaces PATH only on commit() (output_file.hpp): a
// run that fails or is stopped leaves an existing PATH as it was. Rows are buffered and
// written whole (64 kB at a time, or at each flush()), so the partial file, even of a
// process killed without warning, ends with a complete row.
#ifndef CABSUSP_PLANT_TRACE_HPP
#define CABSUSP_PLANT_TRACE_HPP

#include <string>
#include <vector>

#include "cabsusp/plant/output_file.hpp"
#include "cabsusp/plant/simulation.hpp"

namespace cabsusp::plant {

class TraceWriter {
 public:
  // Opens PATH.partial and buffers the header. InputError "PATH: what" if PATH cannot be
  // written (a directory, a missing directory, no permission). auto_flush_bytes: see
  // OutputFile (0: rows go out only at flush()).
  explicit TraceWriter(const std::string& path, std::vector<std::string> extra_columns = {},
                       std::size_t auto_flush_bytes = std::size_t{1} << 16);
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  // One row: the present sample of sim, then extra (exactly one value per extra column;
  // std::invalid_argument otherwise).
  void row(const Simulation& sim, const std::vector<std::string>& extra = {});
  // Write out the buffered rows; RunError "PATH.partial: write error: why" if that fails.
  void flush();
  // Flush and rename PATH.partial to PATH (the run succeeded); RunError on failure.
  void commit();

  const std::string& path() const { return out_.path(); }
  const std::string& partial_path() const { return out_.partial_path(); }
  long rows() const { return rows_; }

 private:
  std::size_t n_extra_;
  OutputFile out_;
  std::string text_;  // the row being formatted (its capacity kept from row to row)
  long rows_ = 0;
};

}  // namespace cabsusp::plant

#endif
