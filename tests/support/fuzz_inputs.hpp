#pragma once
// The inputs of the fuzzing corpus and of every crash ever found (tests/fuzz/corpus/<target>/,
// tests/fuzz/regressions/<target>/, filled by scripts/fuzz.sh), for the tests that replay them
// through the parsers in every ordinary and sanitizer build. Header-only; needs FTMR_TEST_DIR
// (every ftmr_add_test target has it).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftmr::test {

struct FuzzInput {
  std::string path;  ///< the file, for messages
  std::string text;  ///< its bytes
};

/// Every regular file but .gitkeep of tests/fuzz/<sub> for each sub (e.g. "corpus/airframe"),
/// folder by folder, sorted by name. Throws std::runtime_error if a folder is missing.
inline std::vector<FuzzInput> fuzz_inputs(std::initializer_list<const char*> subs) {
  namespace fs = std::filesystem;
  std::vector<FuzzInput> inputs;
  for (const char* sub : subs) {
    const fs::path dir = fs::path(FTMR_TEST_DIR) / ".." / "fuzz" / sub;
    if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": expected a folder of fuzz inputs");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != ".gitkeep") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
      std::ifstream f(p, std::ios::binary);
      std::ostringstream s;
      s << f.rdbuf();
      inputs.push_back({p.string(), s.str()});
    }
  }
  return inputs;
}

}  // namespace ftmr::test
