// trace.cpp — the plant's CSV trace (trace.hpp).
#include "cabsusp/plant/trace.hpp"

#include <cstdio>
#include <stdexcept>

#include "cabsusp/plant/errors.hpp"

namespace cabsusp::plant {

namespace {
constexpr const char* kPlantHeader =
    "t_s,d_L_m,d_R_m,vrel_L_mps,vrel_R_mps,a_L_mps2,a_R_mps2,i_L_A,i_R_A,"
    "adc_llv,adc_rlv,adc_vrel_l,adc_vrel_r,adc_acc_l,adc_acc_r,"
    "u_L_mps,u_R_mps,zdot_mps,rollrate_radps,pitchrate_radps,f_bump_L_N,f_bump_R_N,"
    "f_damper_L_N,f_damper_R_N,dP_N,a_bpost_x_mps2,a_bpost_y_mps2,a_bpost_z_mps2";
}  // namespace

TraceWriter::TraceWriter(const std::string& path, std::vector<std::string> extra_columns,
                         std::size_t auto_flush_bytes)
    : n_extra_(extra_columns.size()), out_(path, auto_flush_bytes) {
  std::string header = kPlantHeader;
  for (const std::string& c : extra_columns) header += "," + c;
  header += '\n';
  out_.write(header);
}

void TraceWriter::row(const Simulation& sim, const std::vector<std::string>& extra) {
  if (extra.size() != n_extra_) {
    throw std::invalid_argument("TraceWriter::row: " + std::to_string(extra.size()) +
                                " extra values for " + std::to_string(n_extra_) + " columns");
  }
  const PlantSample& p = sim.sample();
  const ModelOutputs& o = p.phys;
  const auto& c = p.adc.counts;
  char line[1024];
  const int n = std::snprintf(
      line, sizeof line,
      "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u,%u,%u,%u,%u,"
      "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
      p.t_s, o.d_m[0], o.d_m[1], o.vrel_mps[0], o.vrel_mps[1], o.acc_mps2[0], o.acc_mps2[1],
      o.current_a[0], o.current_a[1], unsigned{c[0]}, unsigned{c[1]}, unsigned{c[2]},
      unsigned{c[3]}, unsigned{c[4]}, unsigned{c[5]}, p.frame_velocity_mps[0],
      p.frame_velocity_mps[1], o.rdot[0], o.rdot[1], o.rdot[2], o.bump_force_n[0],
      o.bump_force_n[1], o.damper_force_n[0], o.damper_force_n[1], sim.state()[Model::DP],
      o.bpost_acc_mps2[0], o.bpost_acc_mps2[1], o.bpost_acc_mps2[2]);
  if (n < 0 || static_cast<std::size_t>(n) >= sizeof line) {
    throw RunError(out_.partial_path() + ": row too long at t=" + std::to_string(p.t_s) + " s");
  }
  text_.assign(line, static_cast<std::size_t>(n));
  for (const std::string& v : extra) {
    text_ += ',';
    text_ += v;
  }
  text_ += '\n';
  out_.write(text_);  // one whole row: the file never ends inside one
  ++rows_;
}

void TraceWriter::flush() { out_.flush(); }

void TraceWriter::commit() { out_.commit(); }

}  // namespace cabsusp::plant
