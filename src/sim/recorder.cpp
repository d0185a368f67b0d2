#include "ftmr/sim/recorder.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "ftmr/sim/simulator.hpp"

namespace ftmr {

Recorder::Recorder(int num_rotors, std::size_t capacity, std::string command_unit)
    : num_rotors_(num_rotors), command_unit_(std::move(command_unit)) {
  if (num_rotors < 1 || num_rotors > kMaxRotors)
    throw std::invalid_argument("Recorder: num_rotors: expected 1.." + std::to_string(kMaxRotors) + ", got " +
                                std::to_string(num_rotors));
  const bool unit_ok = std::all_of(command_unit_.begin(), command_unit_.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '%' || c == '/';
  });
  if (!unit_ok)
    throw std::invalid_argument("Recorder: command_unit: expected letters, digits, '_', '%' or '/', got \"" +
                                command_unit_ + "\"");
  samples_.reserve(capacity);
}

void Recorder::record(const Simulator& sim) {
  record(sim.time(), sim.state(), sim.last_commanded(), sim.last_applied(), sim.last_excess());
}

void Recorder::record(double t, const State& x, const RotorVec& commanded, const RotorVec& applied, double excess) {
  if (commanded.size() != num_rotors_ || applied.size() != num_rotors_)
    throw std::invalid_argument("Recorder::record: commanded/applied: expected size " + std::to_string(num_rotors_) +
                                ", got " + std::to_string(commanded.size()) + "/" + std::to_string(applied.size()));
  samples_.push_back(Sample{t, x, commanded, applied, excess});
}

double Recorder::saturation_time(double dt) const noexcept {
  const auto n = std::count_if(samples_.begin(), samples_.end(), [](const Sample& s) { return s.excess > 0; });
  return dt * static_cast<double>(n);
}

double Recorder::max_excess() const noexcept {
  double m = 0.0;
  for (const Sample& s : samples_) m = std::max(m, s.excess);
  return m;
}

std::string Recorder::csv_header(int num_rotors, const std::string& command_unit) {
  const std::string u = command_unit.empty() ? "" : "_" + command_unit;
  std::string h =
      "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,phi_rad,theta_rad,psi_rad,p_radps,q_radps,r_radps";
  for (int i = 0; i < num_rotors; ++i) h += ",cmd_" + std::to_string(i) + u;
  for (int i = 0; i < num_rotors; ++i) h += ",applied_" + std::to_string(i) + u;
  h += ",excess" + u;
  return h;
}

void Recorder::write_csv(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::out | std::ios::trunc);
    if (!out) throw std::runtime_error("Recorder::write_csv: cannot open '" + tmp + "' for writing (target '" + path + "')");
    out.precision(std::numeric_limits<double>::max_digits10);
    out << csv_header(num_rotors_, command_unit_) << '\n';
    for (const Sample& s : samples_) {
      out << s.t;
      for (int k = 0; k < s.x.size(); ++k) out << ',' << s.x(k);
      for (int i = 0; i < num_rotors_; ++i) out << ',' << s.commanded(i);
      for (int i = 0; i < num_rotors_; ++i) out << ',' << s.applied(i);
      out << ',' << s.excess << '\n';
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error("Recorder::write_csv: write to '" + tmp + "' failed (target '" + path + "')");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("Recorder::write_csv: cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

}  // namespace ftmr
