// ftmr-report: for every airframe preset (*.toml in a directory) print one JSON object with the
// 6 x n effectiveness matrix (rows tau_x tau_y tau_z f_x f_y f_z, per command unit), the singular
// values and condition number of the 4 x n hover map [tau; f_z], and a single-rotor-failure table
// (ranks, smallest singular value, whether zero-torque hover at m g is attainable within the
// command limits). Logic: ftmr::analyse_directory (core/report.hpp); this file only does JSON.
//
//   ftmr-report [--airframes DIR] [--out FILE]
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/report.hpp"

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
    f["failed_rotor"] = c.failed_rotor;
    f["rank_hover_map"] = c.rank_hover_map;
    f["rank_torque_map"] = c.rank_torque_map;
    f["min_singular_value"] = number_or_null(c.min_singular_value);
    f["hover"] = hover_json(c.hover);
    fails.push_back(f);
  }
  j["single_failures"] = fails;
  return j;
}

/// Writes `text` to `path` via a temporary file in the same directory and a rename.
void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing (target " + path + ")");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());  // never leave a partial file behind
      throw std::runtime_error(tmp + ": write failed (target " + path + ")");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename " + tmp + " to it");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Summarise airframe presets: effectiveness, conditioning, single-rotor-failure hover"};
  std::string dir = std::string(FTMR_DATA_DIR) + "/airframes";
  std::string out_path;
  app.add_option("--airframes", dir, "directory of airframe *.toml files")->capture_default_str();
  app.add_option("--out", out_path, "write the JSON here (atomically) instead of stdout");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto reports = ftmr::analyse_directory(dir);
    json doc;
    doc["airframes_dir"] = dir;
    doc["airframes"] = json::array();
    for (const auto& r : reports) doc["airframes"].push_back(report_json(r));
    const std::string text = doc.dump(2) + "\n";
    if (out_path.empty()) {
      std::cout << text;
    } else {
      write_atomically(out_path, text);
      std::cerr << "ftmr-report: wrote " << reports.size() << " airframes to " << out_path << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "ftmr-report: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
