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
// Rows are buffered; flush() (and the destructor) write them out whole, so a run stopped on
// a signal leaves a trace whose every line is complete.
#ifndef CABSUSP_PLANT_TRACE_HPP
#define CABSUSP_PLANT_TRACE_HPP

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cabsusp/plant/simulation.hpp"

namespace cabsusp::plant {

class TraceWriter {
 public:
  // Creates (truncates) path and writes the header. InputError "PATH: cannot write: why"
  // if it cannot be opened.
  explicit TraceWriter(const std::string& path, std::vector<std::string> extra_columns = {});
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  // One row: the present sample of sim, then extra (exactly one value per extra column;
  // std::invalid_argument otherwise).
  void row(const Simulation& sim, const std::vector<std::string>& extra = {});
  // Write out the buffered rows; RunError "PATH: write error" if that fails.
  void flush();

  const std::string& path() const { return path_; }
  long rows() const { return rows_; }

 private:
  std::string path_;
  std::size_t n_extra_;
  std::vector<char> buffer_;                              // the stream's buffer: outlives it
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> fp_;
  long rows_ = 0;
};

}  // namespace cabsusp::plant

#endif
