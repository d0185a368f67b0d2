// Comparison of a scenario I-2 grid with the authors' grids (data/reference/upstream_grid.json,
// layout in data/reference/README.md): grids[ctrl].standalone[metric][i_phi][i_theta] and
// grids[ctrl].planner["0"|"20"|"40"|"60"][metric][i_phi][i_theta], phi0 = (-40 + i_phi) deg,
// theta0 = (-40 + i_theta) deg.
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ftmr/scenario/scenarios.hpp"

namespace ftmr {
namespace {

using json = nlohmann::json;

/// Their figures of one cell as RunFigures (their sat_time counts any excess > 0).
bool their_cell(const json& side, int i, int j, RunFigures* f) {
  auto at = [&](const char* key, double* v) {
    if (!side.contains(key)) return false;
    const json& a = side.at(key);
    if (!a.is_array() || static_cast<int>(a.size()) <= i || !a[static_cast<size_t>(i)].is_array() ||
        static_cast<int>(a[static_cast<size_t>(i)].size()) <= j)
      return false;
    const json& x = a[static_cast<size_t>(i)][static_cast<size_t>(j)];
    if (!x.is_number()) return false;
    *v = x.get<double>();
    return true;
  };
  double cg = 0, ca = 0;
  if (!(at("att_err_max_rad", &f->max_attitude_error_rad) && at("alt_err_signed_m", &f->alt_err_signed_m) &&
        at("sat_excess_max_N", &f->sat_excess_max_N) && at("sat_time_s", &f->sat_time_s) &&
        at("crash_ground", &cg) && at("crash_attitude", &ca)))
    return false;
  f->crash_ground = cg != 0;
  f->crash_attitude = ca != 0;
  return true;
}

void best_into(RunFigures* b, const RunFigures& f, bool first) {
  if (first) {
    *b = f;
    return;
  }
  b->max_attitude_error_rad = std::fmin(b->max_attitude_error_rad, f.max_attitude_error_rad);
  b->sat_time_s = std::fmin(b->sat_time_s, f.sat_time_s);
  b->sat_excess_max_N = std::fmin(b->sat_excess_max_N, f.sat_excess_max_N);
  if (std::abs(f.alt_err_signed_m) < std::abs(b->alt_err_signed_m)) b->alt_err_signed_m = f.alt_err_signed_m;
  b->crash_ground = b->crash_ground && f.crash_ground;
  b->crash_attitude = b->crash_attitude && f.crash_attitude;
}

GridMeans means(const std::vector<RunFigures>& v, double duration) {
  std::vector<const RunFigures*> ptrs;
  ptrs.reserve(v.size());
  for (const RunFigures& f : v) ptrs.push_back(&f);
  return grid_means(ptrs, duration);
}

/// Lattice index of an angle (rad) on their -40:1:40 deg grid, or -1.
int lattice(double rad) {
  const double deg = rad / kScenarioDeg;
  const double r = std::round(deg);
  if (std::abs(deg - r) > 1e-6 || r < -40 || r > 40) return -1;
  return static_cast<int>(r) + 40;
}

std::string pe_key(double rad) {
  const double deg = rad / kScenarioDeg;
  const double r = std::round(deg);
  if (std::abs(deg - r) > 1e-6) return "";
  return std::to_string(static_cast<int>(r));
}

}  // namespace

const char* to_string(UpstreamStatus s) noexcept {
  switch (s) {
    case UpstreamStatus::kOk: return "ok";
    case UpstreamStatus::kFileMissing: return "file_missing";
    case UpstreamStatus::kBadFile: return "bad_file";
    case UpstreamStatus::kNoCommonCells: return "no_common_cells";
  }
  return "?";
}

UpstreamComparison compare_with_upstream(const GridReport& grid, double duration, const std::string& path) {
  UpstreamComparison cmp;
  std::ifstream in(path);
  if (!in) {
    cmp.status = UpstreamStatus::kFileMissing;
    cmp.message = "upstream file '" + path + "' not found or not readable: comparison skipped";
    return cmp;
  }
  json doc;
  try {
    in >> doc;
  } catch (const std::exception& e) {
    cmp.status = UpstreamStatus::kBadFile;
    cmp.message = "upstream file '" + path + "': JSON parse error: " + e.what();
    return cmp;
  }
  if (!doc.contains("grids") || !doc.at("grids").is_object()) {
    cmp.status = UpstreamStatus::kBadFile;
    cmp.message = "upstream file '" + path + "': expected an object 'grids'";
    return cmp;
  }
  const json& grids = doc.at("grids");
  int common = -1;
  std::ostringstream notes;
  for (const GridController& gc : grid.controllers) {
    const std::string name = to_string(gc.law);
    if (!grids.contains(name)) {
      notes << "no upstream grid for " << name << "; ";
      continue;
    }
    const json& g = grids.at(name);
    if (!g.contains("standalone") || !g.contains("planner")) {
      cmp.status = UpstreamStatus::kBadFile;
      cmp.message = "upstream file '" + path + "': grids." + name + " lacks 'standalone' or 'planner'";
      return cmp;
    }
    const json& pl = g.at("planner");
    // Candidates present on both sides (ours by position in grid.phi_pe).
    std::vector<std::pair<size_t, std::string>> both;
    for (size_t p = 0; p < grid.phi_pe.size(); ++p) {
      const std::string k = pe_key(grid.phi_pe[p]);
      if (!k.empty() && pl.contains(k)) both.emplace_back(p, k);
    }
    UpstreamControllerComparison cc;
    cc.law = gc.law;
    std::vector<RunFigures> th_sa, our_sa, th_best, our_best;
    std::vector<std::vector<RunFigures>> th_p(both.size()), our_p(both.size());
    bool shape_ok = true;
    for (const GridCell& cell : gc.cells) {
      const int i = lattice(cell.phi0), j = lattice(cell.theta0);
      if (i < 0 || j < 0) continue;
      RunFigures f;
      if (!their_cell(g.at("standalone"), i, j, &f)) {
        shape_ok = false;
        break;
      }
      th_sa.push_back(f);
      our_sa.push_back(cell.standalone);
      // Best over the common candidates, elementwise on both sides (the same rule).
      RunFigures tb, ob;
      for (size_t q = 0; q < both.size(); ++q) {
        RunFigures t;
        if (!their_cell(pl.at(both[q].second), i, j, &t)) {
          shape_ok = false;
          break;
        }
        th_p[q].push_back(t);
        const RunFigures& o = cell.planner[both[q].first];
        our_p[q].push_back(o);
        best_into(&tb, t, q == 0);
        best_into(&ob, o, q == 0);
      }
      if (!shape_ok) break;
      if (!both.empty()) {
        th_best.push_back(tb);
        our_best.push_back(ob);
      }
    }
    if (!shape_ok) {
      cmp.status = UpstreamStatus::kBadFile;
      cmp.message = "upstream file '" + path + "': grids." + name + " is not an 81 x 81 grid of numbers";
      return cmp;
    }
    const double T = duration;
    cc.standalone.theirs = means(th_sa, T);
    cc.standalone.ours = means(our_sa, T);
    cc.planner_best.theirs = means(th_best, T);
    cc.planner_best.ours = means(our_best, T);
    for (size_t q = 0; q < both.size(); ++q)
      cc.planner_by_phi_pe.push_back({grid.phi_pe[both[q].first], {means(th_p[q], T), means(our_p[q], T)}});
    common = static_cast<int>(th_sa.size());
    cmp.controllers.push_back(std::move(cc));
  }
  cmp.cells = common < 0 ? 0 : common;
  if (cmp.cells == 0) {
    cmp.status = UpstreamStatus::kNoCommonCells;
    cmp.message = "no grid cell lies on the upstream -40:1:40 deg lattice (or no common controller): " + notes.str();
    return cmp;
  }
  cmp.message = "means over " + std::to_string(cmp.cells) +
                " common cells; planner best = elementwise best over the phi_PE candidates present on both "
                "sides (their crash flags: crashed in every candidate); their sat_time counts any excess > 0 N. " +
                notes.str();
  return cmp;
}

}  // namespace ftmr
