// libFuzzer target: the shard-file reader of ftmr-merge (io/shard_io.hpp) and the envelope and
// tilt kinds behind it (io/envelope_io.hpp, io/tilt_design_io.hpp). Any input must give a shard
// (and then an envelope shard, a tilt merge and a sweep check) or BadInput; anything else (another
// exception, a crash, a sanitizer report, an allocation beyond the bounds) is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "ftmr/io/envelope_io.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/io/tilt_design_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const ftmr::io::ShardFile f = ftmr::io::read_shard_stream(in, "fuzz_shard_0_of_1.jsonl");
    if (f.case_lines.size() != f.indices.size()) __builtin_trap();
    try {
      (void)ftmr::io::envelope_shard_from(f);
    } catch (const ftmr::io::BadInput&) {
    }
    try {
      (void)ftmr::io::merge_tilt_shards({f});
    } catch (const ftmr::io::BadInput&) {
    }
    ftmr::io::check_one_sweep({f}, static_cast<long>(f.indices.size()) * f.shard_count);
  } catch (const ftmr::io::BadInput&) {
  }
  return 0;
}
