// Rotor-by-rotor comparison of two descriptions (include/ftmr/import/consistency.hpp).
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/format.hpp"
#include "ftmr/import/consistency.hpp"

namespace ftmr::import {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string num6(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

const char* spin_name(Spin s) { return s == Spin::kCW ? "cw" : "ccw"; }

}  // namespace

bool ConsistencyOptions::IsValid(std::string* why) const {
  const auto check = [&](double v, const char* name) {
    if (std::isfinite(v) && v > 0) return true;
    if (why) *why = std::string(name) + ": expected a finite value > 0, got " + format_number(v);
    return false;
  };
  return check(position_tolerance_m, "position_tolerance_m") && check(axis_tolerance_rad, "axis_tolerance_rad") &&
         check(thrust_tolerance, "thrust_tolerance") && check(moment_ratio_tolerance_m, "moment_ratio_tolerance_m") &&
         check(drag_tolerance, "drag_tolerance");
}

ConsistencyReport compare_rotors(const std::vector<ImportedRotor>& a, const std::vector<ImportedRotor>& b,
                                 const ConsistencyOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("ConsistencyOptions: " + why);
  ConsistencyReport rep;
  rep.matching = o.matching;
  rep.options = o;
  rep.rotors_a = static_cast<int>(a.size());
  rep.rotors_b = static_cast<int>(b.size());
  if (a.size() != b.size())
    rep.differences.push_back("rotor count: " + std::to_string(a.size()) + " vs " + std::to_string(b.size()));

  // Pairs (i, j).
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(std::min(a.size(), b.size()));
  if (o.matching == RotorMatching::kByNumber) {
    for (int i = 0; i < n; ++i) pairs.emplace_back(i, i);
  } else {
    struct Cand {
      double d;
      int i, j;
    };
    std::vector<Cand> all;
    for (int i = 0; i < static_cast<int>(a.size()); ++i)
      for (int j = 0; j < static_cast<int>(b.size()); ++j)
        all.push_back({(a[static_cast<size_t>(i)].position_B - b[static_cast<size_t>(j)].position_B).norm(), i, j});
    std::stable_sort(all.begin(), all.end(), [](const Cand& x, const Cand& y) { return x.d < y.d; });
    std::vector<bool> used_a(a.size()), used_b(b.size());
    for (const Cand& c : all) {
      if (used_a[static_cast<size_t>(c.i)] || used_b[static_cast<size_t>(c.j)]) continue;
      used_a[static_cast<size_t>(c.i)] = used_b[static_cast<size_t>(c.j)] = true;
      pairs.emplace_back(c.i, c.j);
    }
    std::sort(pairs.begin(), pairs.end());
  }

  // One factor between the position sets, compared where a position acts: the moment arm of a
  // rotor is p x a, so only the part of p perpendicular to the rotor axis a counts (the offset
  // along the axis gives no moment). Least squares: k = sum q_a . q_b / sum |q_a|^2, q = p - (p.a) a.
  const auto perp = [](const ImportedRotor& r, const Vec3& axis) { return Vec3(r.position_B - r.position_B.dot(axis) * axis); };
  const auto pair_axis = [&](int i, int j) {
    const Vec3 s = a[static_cast<size_t>(i)].axis_B.normalized() + b[static_cast<size_t>(j)].axis_B.normalized();
    return s.norm() > 1e-9 ? Vec3(s.normalized()) : Vec3(b[static_cast<size_t>(j)].axis_B.normalized());
  };
  std::optional<double> k_fit;
  {
    double ab = 0, aa = 0;
    bool differ = false;
    for (const auto& [i, j] : pairs) {
      const Vec3 ax = pair_axis(i, j);
      const Vec3 qa = perp(a[static_cast<size_t>(i)], ax), qb = perp(b[static_cast<size_t>(j)], ax);
      ab += qa.dot(qb);
      aa += qa.squaredNorm();
      differ = differ || (a[static_cast<size_t>(i)].position_B - b[static_cast<size_t>(j)].position_B).norm() > o.position_tolerance_m;
    }
    if (differ && aa > 0 && ab > 0 && a.size() == b.size()) {
      const double k = ab / aa;
      bool fits = std::abs(k - 1.0) > 0.01;
      for (const auto& [i, j] : pairs) {
        const Vec3 ax = pair_axis(i, j);
        fits = fits && (k * perp(a[static_cast<size_t>(i)], ax) - perp(b[static_cast<size_t>(j)], ax)).norm() <= o.position_tolerance_m;
      }
      if (fits) k_fit = k;
    }
  }
  rep.uniform_scale = k_fit;

  for (const auto& [i, j] : pairs) {
    const ImportedRotor& ra = a[static_cast<size_t>(i)];
    const ImportedRotor& rb = b[static_cast<size_t>(j)];
    RotorComparison c;
    c.index_a = i;
    c.index_b = j;
    c.label_a = ra.label;
    c.label_b = rb.label;
    c.position_a = ra.position_B;
    c.position_b = rb.position_B;
    c.position_difference_m = (ra.position_B - rb.position_B).norm();
    const double cosang = std::clamp(ra.axis_B.normalized().dot(rb.axis_B.normalized()), -1.0, 1.0);
    c.axis_angle_rad = std::acos(cosang);
    c.spin_a = ra.spin;
    c.spin_b = rb.spin;
    c.relative_thrust_a = ra.relative_thrust;
    c.relative_thrust_b = rb.relative_thrust;
    c.moment_ratio_a = ra.moment_ratio;
    c.moment_ratio_b = rb.moment_ratio;
    double best = INFINITY;
    for (size_t k = 0; k < b.size(); ++k) {
      const double d = (ra.position_B - b[k].position_B).norm();
      if (d < best) {
        best = d;
        c.nearest_b = static_cast<int>(k);
      }
    }
    if (rep.uniform_scale) {
      const Vec3 ax = pair_axis(i, j);
      c.scaled_position_difference_m = (*rep.uniform_scale * perp(ra, ax) - perp(rb, ax)).norm();
    }
    if (!rep.uniform_scale && c.position_difference_m > o.position_tolerance_m) {
      std::string s = "position: " + num(c.position_difference_m) + " m apart > " + num(o.position_tolerance_m) + " m";
      if (c.nearest_b != j) s += " (nearest rotor of the other description: " + b[static_cast<size_t>(c.nearest_b)].label + ")";
      c.differences.push_back(s);
    }
    if (c.axis_angle_rad > o.axis_tolerance_rad)
      c.differences.push_back("axis: " + num(c.axis_angle_rad * 180.0 / M_PI) + " deg apart > " +
                              num(o.axis_tolerance_rad * 180.0 / M_PI) + " deg");
    if (c.spin_a != c.spin_b) c.differences.push_back(std::string("spin: ") + spin_name(c.spin_a) + " vs " + spin_name(c.spin_b));
    if (std::abs(c.relative_thrust_a - c.relative_thrust_b) > o.thrust_tolerance)
      c.differences.push_back("relative thrust: " + num(c.relative_thrust_a) + " vs " + num(c.relative_thrust_b) +
                              " (tolerance " + num(o.thrust_tolerance) + ")");
    if (std::abs(c.moment_ratio_a - c.moment_ratio_b) > o.moment_ratio_tolerance_m)
      c.differences.push_back("moment ratio: " + num(c.moment_ratio_a) + " m vs " + num(c.moment_ratio_b) +
                              " m (tolerance " + num(o.moment_ratio_tolerance_m) + " m)");
    c.reversible_a = ra.reversible;
    c.reversible_b = rb.reversible;
    if (c.reversible_a != c.reversible_b)
      c.differences.push_back(std::string("reversible: ") + (c.reversible_a ? "yes" : "no") + " vs " + (c.reversible_b ? "yes" : "no"));
    c.drag_a = ra.drag;
    c.drag_b = rb.drag;
    if (c.drag_a && c.drag_b) {
      ++rep.drag_compared;
      const auto compare = [&](double x, double y, const char* name, const char* unit) {
        const double scale = std::max(std::abs(x), std::abs(y));
        if (scale > 0 && std::abs(x - y) > o.drag_tolerance * scale)
          c.differences.push_back(std::string(name) + ": " + num(x) + " vs " + num(y) + " " + unit + " (relative difference " +
                                  num(std::abs(x - y) / scale) + " > " + num(o.drag_tolerance) + ")");
      };
      compare(c.drag_a->drag_coefficient, c.drag_b->drag_coefficient, "drag coefficient", "N s/m per rad/s");
      compare(c.drag_a->rolling_moment_coefficient, c.drag_b->rolling_moment_coefficient, "rolling moment coefficient",
              "N s per rad/s");
      compare(c.drag_a->motor_constant, c.drag_b->motor_constant, "motor constant", "N s^2/rad^2");
    }
    if (!c.differences.empty()) ++rep.rotors_differing;
    rep.rotors.push_back(c);
  }
  return rep;
}

MergeResult merge_px4_with_sdf(const Px4Geometry& px4, const SdfModel& model, const AirframeLabel& label,
                               const ConsistencyOptions& o) {
  if (px4.rotors.size() != model.rotors.size())
    throw ImportError(px4.source + " and " + model.source + ": cannot merge: " + std::to_string(px4.rotors.size()) +
                      " PX4 rotors (CA_ROTOR_COUNT) vs " + std::to_string(model.rotors.size()) + " motor plugins");
  MergeResult out;
  out.comparison = compare_rotors(rotors_from_px4(px4), rotors_from_sdf(model), o);
  if (out.comparison.uniform_scale)
    out.disagreements.push_back("positions: the PX4 geometry is the model's divided by k = " + num6(*out.comparison.uniform_scale) +
                                " (PX4's allocation is scale-free, so the script need not be in metres): the model's positions used");
  for (const std::string& d : out.comparison.differences) out.disagreements.push_back(d);
  SdfModel merged = model;
  merged.rotors.clear();
  for (const RotorComparison& c : out.comparison.rotors) {
    SdfRotor r = model.rotors[static_cast<size_t>(c.index_b)];
    const Px4Rotor& p = px4.rotors[static_cast<size_t>(c.index_a)];
    r.spin = p.moment_ratio > 0 ? Spin::kCCW : Spin::kCW;
    r.reversible = p.reversible;
    for (const std::string& d : c.differences) {
      const bool px4_side = d.rfind("spin", 0) == 0 || d.rfind("reversible", 0) == 0;
      out.disagreements.push_back("rotor " + std::to_string(c.index_a + 1) + " (" + c.label_a + " / " + c.label_b + "): " + d +
                                  (px4_side ? ": PX4's used" : ": the model's used"));
    }
    merged.rotors.push_back(r);
  }
  out.airframe = airframe_from_sdf(merged, label);
  return out;
}

}  // namespace ftmr::import
