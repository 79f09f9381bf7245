// trace.cpp — the plant's CSV trace (trace.hpp).
#include "cabsusp/plant/trace.hpp"

#include <cerrno>
#include <cstring>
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

TraceWriter::TraceWriter(const std::string& path, std::vector<std::string> extra_columns)
    : path_(path), n_extra_(extra_columns.size()), buffer_(std::size_t{1} << 16),
      fp_(nullptr, &std::fclose) {
  fp_.reset(std::fopen(path.c_str(), "w"));
  if (!fp_) throw InputError(path + ": cannot write: " + std::strerror(errno));
  std::setvbuf(fp_.get(), buffer_.data(), _IOFBF, buffer_.size());
  std::fputs(kPlantHeader, fp_.get());
  for (const std::string& c : extra_columns) {
    std::fputc(',', fp_.get());
    std::fputs(c.c_str(), fp_.get());
  }
  std::fputc('\n', fp_.get());
}

TraceWriter::~TraceWriter() {
  if (fp_) std::fflush(fp_.get());  // errors were reported by flush() if the user called it
}

void TraceWriter::row(const Simulation& sim, const std::vector<std::string>& extra) {
  if (extra.size() != n_extra_) {
    throw std::invalid_argument("TraceWriter::row: " + std::to_string(extra.size()) +
                                " extra values for " + std::to_string(n_extra_) + " columns");
  }
  std::FILE* out = fp_.get();
  const PlantSample& p = sim.sample();
  const ModelOutputs& o = p.phys;
  const auto& c = p.adc.counts;
  std::fprintf(out,
               "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u,%u,%u,%u,%u,"
               "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
               p.t_s, o.d_m[0], o.d_m[1], o.vrel_mps[0], o.vrel_mps[1], o.acc_mps2[0],
               o.acc_mps2[1], o.current_a[0], o.current_a[1], unsigned{c[0]}, unsigned{c[1]},
               unsigned{c[2]}, unsigned{c[3]}, unsigned{c[4]}, unsigned{c[5]},
               p.frame_velocity_mps[0], p.frame_velocity_mps[1], o.rdot[0], o.rdot[1],
               o.rdot[2], o.bump_force_n[0], o.bump_force_n[1], o.damper_force_n[0],
               o.damper_force_n[1], sim.state()[Model::DP], o.bpost_acc_mps2[0],
               o.bpost_acc_mps2[1], o.bpost_acc_mps2[2]);
  for (const std::string& v : extra) {
    std::fputc(',', out);
    std::fputs(v.c_str(), out);
  }
  std::fputc('\n', out);
  ++rows_;
}

void TraceWriter::flush() {
  if (std::fflush(fp_.get()) != 0 || std::ferror(fp_.get())) {
    throw RunError(path_ + ": write error");
  }
}

}  // namespace cabsusp::plant
