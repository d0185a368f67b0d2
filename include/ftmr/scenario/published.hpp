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
