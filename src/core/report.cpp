#include "ftmr/core/report.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/numerics.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

using numerics::binomial;
using numerics::next_combination;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

bool ReportOptions::IsValid(std::string* why) const {
  if (!(rank_tolerance > 0) || !std::isfinite(rank_tolerance))
    return InvalidBecause(why, "rank_tolerance: expected a finite value > 0, got " + fmt(rank_tolerance));
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    return InvalidBecause(why, "tolerance: expected a finite value > 0, got " + fmt(tolerance));
  if (max_vertex_candidates < 1)
    return InvalidBecause(why, "max_vertex_candidates: expected >= 1, got " + std::to_string(max_vertex_candidates));
  return true;
}

const char* to_string(HoverStatus s) {
  switch (s) {
    case HoverStatus::kAttainable: return "attainable";
    case HoverStatus::kNotAttainable: return "not_attainable";
    case HoverStatus::kUnknown: return "unknown";
  }
  return "unknown";
}

Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> hover_map(const WrenchMap& W) {
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> B(4, W.cols());
  B.topRows<3>() = W.topRows<3>();
  B.row(3) = W.row(5);
  return B;
}

int numerical_rank(const Eigen::MatrixXd& M, double rank_tolerance) {
  if (M.size() == 0) return 0;
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues();
  if (s.size() == 0 || !(s[0] > 0)) return 0;
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s[i] > rank_tolerance * s[0]) ++r;
  return r;
}

HoverCheck check_hover(const Airframe& a, RotorMask failed, const ReportOptions& opt) {
  ValidateOrThrow(opt, "ReportOptions");
  const int n = a.num_rotors();
  std::vector<int> healthy;
  for (int i = 0; i < n; ++i)
    if (!(failed & rotor_bit(i))) healthy.push_back(i);
  const int m = static_cast<int>(healthy.size());

  HoverCheck out;
  const Eigen::MatrixXd B = hover_map(effectiveness(a, failed, FailedColumns::kRemoved));
  Eigen::Vector4d b(0, 0, 0, a.weight());
  Eigen::VectorXd lo(m), hi(m);
  for (int k = 0; k < m; ++k) {
    lo[k] = a.rotors[static_cast<size_t>(healthy[static_cast<size_t>(k)])].command_min;
    hi[k] = a.rotors[static_cast<size_t>(healthy[static_cast<size_t>(k)])].command_max;
  }
  if (m == 0) {
    out.status = HoverStatus::kNotAttainable;
    out.reason = "no healthy rotor";
    out.residual = b.norm();
    return out;
  }
  const double eq_tol = opt.tolerance * std::max(1.0, b.norm());
  const double box_tol = opt.tolerance * std::max(1.0, (hi - lo).maxCoeff());

  Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(opt.rank_tolerance);
  const int rank = static_cast<int>(svd.rank());
  const Eigen::VectorXd u0 = svd.solve(b);
  out.residual = (B * u0 - b).cwiseAbs().maxCoeff();
  if (out.residual > eq_tol) {
    out.status = HoverStatus::kNotAttainable;
    out.reason = "zero torque with f_z = m g is outside the range of the hover map (least-squares residual " +
                 fmt(out.residual) + ")";
    return out;
  }
  const auto store = [&](const Eigen::VectorXd& u, const std::string& reason) {
    out.status = HoverStatus::kAttainable;
    out.reason = reason;
    out.command = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < m; ++k) out.command[healthy[static_cast<size_t>(k)]] = u[k];
    out.residual = (B * u - b).cwiseAbs().maxCoeff();
  };
  const auto in_box = [&](const Eigen::VectorXd& u) {
    return ((u - lo).array() >= -box_tol).all() && ((hi - u).array() >= -box_tol).all();
  };
  if (in_box(u0)) {
    store(u0, "minimum-norm solution is within the command limits");
    return out;
  }
  const int k = m - rank;  // kernel dimension
  if (k == 0) {
    out.status = HoverStatus::kNotAttainable;
    out.reason = "the hover command is unique and violates the command limits";
    return out;
  }
  const double candidates = binomial(m, k) * std::pow(2.0, k);
  if (candidates > static_cast<double>(opt.max_vertex_candidates)) {
    out.status = HoverStatus::kUnknown;
    out.reason = "vertex enumeration would need " + fmt(candidates) + " candidates (> max_vertex_candidates)";
    return out;
  }
  const Eigen::MatrixXd N = svd.matrixV().rightCols(k);  // orthonormal basis of ker(B)
  std::vector<int> idx(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) idx[static_cast<size_t>(i)] = i;
  Eigen::MatrixXd Ns(k, k);
  Eigen::VectorXd rhs(k);
  do {
    for (int i = 0; i < k; ++i) Ns.row(i) = N.row(idx[static_cast<size_t>(i)]);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Ns);
    if (!lu.isInvertible()) continue;
    for (unsigned sides = 0; sides < (1u << k); ++sides) {
      for (int i = 0; i < k; ++i) {
        const int r = idx[static_cast<size_t>(i)];
        rhs[i] = ((sides >> i) & 1u ? hi[r] : lo[r]) - u0[r];
      }
      const Eigen::VectorXd u = u0 + N * lu.solve(rhs);
      if (in_box(u)) {
        store(u, "vertex of the feasible command polytope found by enumeration");
        return out;
      }
    }
  } while (next_combination(idx, m));
  out.status = HoverStatus::kNotAttainable;
  out.reason = "no vertex of {u : B u = b} within the command limits (exhaustive enumeration)";
  return out;
}

AirframeReport analyse_airframe(const Airframe& a, const ReportOptions& opt) {
  ValidateOrThrow(opt, "ReportOptions");
  std::string why;
  if (!IsValid(a, &why)) throw std::invalid_argument("airframe \"" + a.name + "\": " + why);
  AirframeReport r;
  r.name = a.name;
  r.source = a.source;
  r.num_rotors = a.num_rotors();
  r.weight = a.weight();
  r.effectiveness = effectiveness(a);
  const Eigen::MatrixXd B = hover_map(r.effectiveness);
  r.singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(B).singularValues();
  r.rank_hover_map = numerical_rank(B, opt.rank_tolerance);
  const Eigen::Index s_last = r.singular_values.size() - 1;
  r.condition_number_defined = r.rank_hover_map == std::min<int>(4, r.num_rotors);
  if (r.condition_number_defined) r.condition_number = r.singular_values[0] / r.singular_values[s_last];
  r.nominal_hover = check_hover(a, 0, opt);
  for (int j = 0; j < r.num_rotors; ++j) {
    RotorFailureCase c;
    c.failed_rotor = j;
    const WrenchMap W = effectiveness(a, rotor_bit(j), FailedColumns::kRemoved);
    const Eigen::MatrixXd Bj = hover_map(W);
    c.rank_hover_map = numerical_rank(Bj, opt.rank_tolerance);
    c.rank_torque_map = numerical_rank(W.topRows<3>(), opt.rank_tolerance);
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(Bj).singularValues();
    c.min_singular_value = s.size() ? s[s.size() - 1] : 0.0;
    c.hover = check_hover(a, rotor_bit(j), opt);
    r.single_failures.push_back(std::move(c));
  }
  return r;
}

std::vector<AirframeReport> analyse_directory(const std::string& directory, const ReportOptions& opt) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw std::invalid_argument("airframes directory \"" + directory + "\": not a readable directory");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(directory, ec))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  if (ec) throw std::invalid_argument("airframes directory \"" + directory + "\": " + ec.message());
  if (files.empty()) throw std::invalid_argument("airframes directory \"" + directory + "\": no *.toml file");
  std::sort(files.begin(), files.end());
  std::vector<AirframeReport> out;
  for (const fs::path& f : files) out.push_back(analyse_airframe(load_airframe(f.string()), opt));
  return out;
}

}  // namespace ftmr
