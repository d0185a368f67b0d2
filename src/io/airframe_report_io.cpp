#include "ftmr/io/airframe_report_io.hpp"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace ftmr::io {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json matrix_json(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(number_or_null(M(i, j)));
    rows.push_back(row);
  }
  return rows;
}

json vector_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number_or_null(v[i]));
  return a;
}

json hover_json(const ftmr::HoverCheck& h) {
  json j;
  j["status"] = ftmr::to_string(h.status);
  j["reason"] = h.reason;
  j["command"] = h.status == ftmr::HoverStatus::kAttainable ? vector_json(h.command) : json(nullptr);
  j["residual"] = number_or_null(h.residual);
  return j;
}

json report_json(const ftmr::AirframeReport& r) {
  json j;
  j["name"] = r.name;
  j["source"] = r.source;
  j["num_rotors"] = r.num_rotors;
  j["hover_weight_N"] = r.weight;
  j["effectiveness_rows"] = {"tau_x", "tau_y", "tau_z", "f_x", "f_y", "f_z"};
  j["effectiveness"] = matrix_json(r.effectiveness);
  j["hover_map_singular_values"] = vector_json(r.singular_values);
  j["hover_map_rank"] = r.rank_hover_map;
  if (r.condition_number_defined) {
    j["hover_map_condition_number"] = number_or_null(r.condition_number);
  } else {
    j["hover_map_condition_number"] = nullptr;
    j["hover_map_condition_number_reason"] = "hover map is rank deficient";
  }
  j["nominal_hover"] = hover_json(r.nominal_hover);
  json fails = json::array();
  for (const auto& c : r.single_failures) {
    json f;
    f["failed_rotor"] = c.failed_rotor + 1;  // 1-based, as at the CLI (header comment)
    f["rank_hover_map"] = c.rank_hover_map;
    f["rank_torque_map"] = c.rank_torque_map;
    f["min_singular_value"] = number_or_null(c.min_singular_value);
    f["hover"] = hover_json(c.hover);
    fails.push_back(f);
  }
  j["single_failures"] = fails;
  return j;
}

/// The robustness figures the report page shows (the full object is hover-after-failure's).
json robustness_summary_json(const equilibrium::VerdictRobustness& r) {
  json j;
  j["analysed"] = r.analysed;
  j["fragile"] = r.fragile;
  j["lost_at_found"] = r.lost_at_found;
  j["position_error_m"] = number_or_null(r.position_error);
  j["axis_error_rad"] = number_or_null(r.axis_error);
  const std::string why = r.reason.empty() ? "not computed" : r.reason;
  auto put = [&](const char* key, const std::optional<double>& v) {
    if (v && std::isfinite(*v)) {
      j[key] = *v;
    } else {
      j[key] = nullptr;
      j[std::string(key) + "_reason"] = why;
    }
  };
  put("worst_case_margin_N", r.worst_case_margin);
  put("found_margin_N", r.found_margin);
  j["reason"] = r.reason;
  return j;
}

}  // namespace

std::string airframe_summaries_json(const std::string& dir, const std::vector<equilibrium::AirframeSummary>& summaries) {
  json doc;
  doc["airframes_dir"] = dir;
  doc["airframes"] = json::array();
  for (const auto& s : summaries) {
    json a = report_json(s.report);
    // Survival headline (docs/verdict-robustness.md §7): each single failure in one class.
    std::map<std::string, int> classes{{"survived", 0}, {"boundary", 0}, {"fragile", 0}, {"lost", 0}};
    for (auto& f : a["single_failures"]) {
      const int rotor = f["failed_rotor"].get<int>() - 1;
      for (const auto& c : s.hover.cases) {
        if (c.failed.size() != 1 || c.failed[0] != rotor) continue;
        f["verdict"] = equilibrium::to_string(c.verdict);
        f["verdict_reason"] = c.verdict_reason;
        if (c.still.exists) {
          f["still_hover_margin_N"] = number_or_null(*c.still.margin);
        } else {
          f["still_hover_margin_N"] = nullptr;
          f["still_hover_margin_N_reason"] = c.still.reason;
        }
        if (c.spinning.exists) {
          f["spinning_hover_margin_N"] = number_or_null(*c.spinning.margin);
        } else {
          f["spinning_hover_margin_N"] = nullptr;
          f["spinning_hover_margin_N_reason"] = c.spinning.reason;
        }
        // What sets the spinning figure (the vehicle or a search cap) and, for an airframe without
        // any yaw damping, the least body yaw damping with a spinning hover (docs/hover-verdicts.md).
        f["spinning_decided_by"] = equilibrium::to_string(c.spinning.decided_by);
        f["rotor_drag"] = c.spinning.rotor_drag;
        if (c.spinning.yaw_damping.computed && c.spinning.yaw_damping.min_yaw_damping)
          f["min_yaw_damping_N_m_s"] = number_or_null(*c.spinning.yaw_damping.min_yaw_damping);
        const std::string cls = equilibrium::to_string(equilibrium::survival_class(c, s.survival_threshold_N));
        f["survival"] = cls;
        ++classes[cls];
        f["robustness"] = robustness_summary_json(c.robustness);
      }
    }
    const auto& ro = s.hover.options.robustness;
    a["single_failure_survival"] = {{"survived", classes["survived"]},
                                    {"boundary", classes["boundary"]},
                                    {"fragile", classes["fragile"]},
                                    {"lost", classes["lost"]},
                                    {"of", static_cast<int>(a["single_failures"].size())},
                                    {"threshold_N", number_or_null(s.survival_threshold_N)},
                                    {"threshold_fraction_of_max_rotor_thrust", number_or_null(ro.survival_margin_fraction)},
                                    {"position_error_m", number_or_null(ro.position_error)},
                                    {"axis_error_rad", number_or_null(ro.axis_error)},
                                    {"rule",
                                     "survived: margin > threshold and not fragile; boundary: margin <= threshold; "
                                     "fragile: margin > threshold but the verdict is not guaranteed under the "
                                     "geometry error (controllable / still only); lost: none"}};
    a["warnings"] = s.warnings;  // the plausibility warnings every CLI prints at load
    doc["airframes"].push_back(a);
  }
  return doc.dump(2) + "\n";
}

std::string airframe_reports_json(const std::string& dir, const std::vector<AirframeReport>& reports) {
  json doc;
  doc["airframes_dir"] = dir;
  doc["airframes"] = json::array();
  for (const auto& r : reports) doc["airframes"].push_back(report_json(r));
  return doc.dump(2) + "\n";
}

}  // namespace ftmr::io
