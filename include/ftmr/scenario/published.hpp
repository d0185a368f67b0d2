#pragma once
// The published figures the scenarios are compared with, in one place: Nam et al. Table 3
// (attitude RMSE, scenarios I and II; docs/authors-code.md A20), Table 4 (scenario III, planner
// vs reference governor; A21) and the authors' 81 x 81 grid means of scenario I-2 (A19). The
// scenario reports pair them with their own figures (ScenarioSpec::paper).
#include <array>
#include <optional>

#include "ftmr/control/ndi_ftc.hpp"

namespace ftmr {

/// Paper Table 3 (attitude RMSE, deg): scenario I / II, stand-alone and with planner.
struct Table3Row {
  VirtualControl law;
  double scen1_standalone, scen1_planner, scen2_standalone, scen2_planner;
};
std::array<Table3Row, 3> paper_table3() noexcept;
/// The row of `law` (every law of the paper has one).
std::optional<Table3Row> paper_table3(VirtualControl law) noexcept;

/// The figure of a scenario report a Table 3 value is paired with (docs/results.md, "Table 3").
enum class Table3Metric {
  /// RMSE of [phi - phi_d, theta - theta_d] against the reference flown (report key
  /// "rmse_attitude_deg" / "rmse_deg"): Table 3's "attitude tracking error".
  kTracking,
  /// RMSE of [phi - phi_T, theta - theta_T] against the final target (phi_PE with the planner, level
  /// for stand-alone hover; report key "rmse_target_deg"): scenario I's "RMSE of attitude to
  /// converge to the designed PE state" (Section 5.1).
  kToTarget,
};
/// The report key of the metric: "rmse_tracking" / "rmse_to_target".
const char* to_string(Table3Metric m) noexcept;
/// The metric a Table 3 entry is paired with: scenario I (column 1) both sides kToTarget
/// (stand-alone hover: target = reference = level, the two coincide); scenario II (column 2)
/// both sides kTracking.
Table3Metric table3_metric(int column, bool with_planner) noexcept;

/// Paper Table 4: collision rate %, attitude RMSE deg, mean and worst execution time s.
struct Table4Row {
  const char* name;
  double collision_percent, rmse_deg, mean_s, worst_s;
};
/// [0] the proposed motion planner, [1] the reference governor.
std::array<Table4Row, 2> paper_table4() noexcept;

/// The authors' means over their 81 x 81 grid (scenario I-2; deg, % of the run time).
struct AuthorsGridMeans {
  VirtualControl law;
  double standalone_att_err_deg, planner_att_err_deg;
  double standalone_sat_time_percent, planner_sat_time_percent;
};
std::optional<AuthorsGridMeans> authors_grid_means(VirtualControl law) noexcept;

}  // namespace ftmr
