#include "ftmr/scenario/published.hpp"

namespace ftmr {

std::array<Table3Row, 3> paper_table3() noexcept {
  // Nam et al. Table 3 (deg).
  return {{{VirtualControl::kPD, 7.3386, 5.7271, 94.6234, 0.8243},
           {VirtualControl::kSMC, 6.7956, 5.7275, 7.1902, 0.6731},
           {VirtualControl::kBSC, 6.3579, 5.7648, 3.5616, 0.1973}}};
}

std::optional<Table3Row> paper_table3(VirtualControl law) noexcept {
  for (const Table3Row& r : paper_table3())
    if (r.law == law) return r;
  return std::nullopt;
}

const char* to_string(Table3Metric m) noexcept {
  return m == Table3Metric::kTracking ? "rmse_tracking" : "rmse_to_target";
}

Table3Metric table3_metric(int column, bool /*with_planner*/) noexcept {
  // Section 5.1: scenario I is the RMSE "to converge to the designed PE state"; Table 3's
  // caption: "attitude tracking error" (scenario II, the waypoint flight).
  return column == 1 ? Table3Metric::kToTarget : Table3Metric::kTracking;
}

std::array<Table4Row, 2> paper_table4() noexcept {
  // Nam et al. Table 4.
  return {{{"proposed motion planner", 0.0, 0.0136, 2.6141e-6, 1.2e-3},
           {"reference governor", 75.0, 0.0974, 4.068e-3, 0.21}}};
}

std::optional<AuthorsGridMeans> authors_grid_means(VirtualControl law) noexcept {
  // docs/authors-code.md A19: authors' means over 81 x 81 (deg, %).
  switch (law) {
    case VirtualControl::kPD: return AuthorsGridMeans{law, 43.1, 20.8, 4.05, 0.75};
    case VirtualControl::kSMC: return AuthorsGridMeans{law, 41.6, 20.5, 30.1, 0.54};
    case VirtualControl::kBSC: return AuthorsGridMeans{law, 41.3, 20.3, 22.6, 0.71};
  }
  return std::nullopt;
}

}  // namespace ftmr
