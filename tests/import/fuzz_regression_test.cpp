// Replays the fuzzing corpora and every crash input ever found (tests/fuzz/corpus/{px4,sdf}/ and
// tests/fuzz/regressions/{px4,sdf}/, filled by scripts/fuzz.sh) through the importers: each input
// gives a result or an ImportError, nothing else. Runs in every ordinary and sanitizer test build.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "ftmr/import/convert.hpp"

namespace fs = std::filesystem;
using namespace ftmr::import;

namespace {

std::vector<fs::path> inputs(const char* target) {
  std::vector<fs::path> out;
  for (const std::string sub : {"corpus/", "regressions/"}) {
    const fs::path dir = fs::path(FTMR_TEST_DIR) / ".." / "fuzz" / (sub + target);
    REQUIRE(fs::is_directory(dir));
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != ".gitkeep") out.push_back(e.path());
  }
  return out;
}

}  // namespace

TEST_CASE("fuzz corpus and regressions: PX4 parser gives rotors or an ImportError", "[import][fuzz]") {
  int n = 0;
  for (const fs::path& p : inputs("px4")) {
    INFO(p.string());
    try {
      const Px4Geometry g = parse_px4_params(read_import_file(p.string()), p.string());
      CHECK(!g.rotors.empty());
      for (const Px4Rotor& r : g.rotors) CHECK(std::abs(r.axis_FRD.norm() - 1.0) < 1e-12);
    } catch (const ImportError&) {
    }
    ++n;
  }
  CHECK(n >= 5);
}

TEST_CASE("fuzz corpus and regressions: SDF reader gives a model or an ImportError", "[import][fuzz]") {
  // As the fuzz target: one file, includes not followed (max_include_depth 0).
  SdfOptions o;
  o.max_include_depth = 0;
  int n = 0;
  for (const fs::path& p : inputs("sdf")) {
    INFO(p.string());
    try {
      const SdfModel m = load_sdf_model(p.string(), o);
      CHECK(!m.rotors.empty());
      for (size_t k = 0; k < m.rotors.size(); ++k) CHECK(m.rotors[k].motor_number == static_cast<int>(k));
    } catch (const ImportError&) {
    }
    ++n;
  }
  CHECK(n >= 5);
}
