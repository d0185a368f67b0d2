#pragma once
// The one shard-file layer of every sharded sweep (docs/sharding.md):
// verify-envelope and simulate-scenario (I, I-2, III --compare-governor) write, ftmr-merge reads and checks, the kinds
// (io/envelope_io.hpp, io/scenario_shard_io.hpp) only add what their header and case lines hold.
//
// A shard file "<prefix>_shard_<K>_of_<N>.jsonl" is JSON Lines: line 1 a header object
//   {"format":"ftmr-<kind>-shard", ..., "shard":{"index":K,"count":N}, "cases":<case lines>}
// then one object per case with an integer "case" (its index in the whole sweep, i % N == K).
// Shards of one sweep have equal headers apart from "shard", "cases" and "digest"; a merge needs
// every case 0 .. total - 1 exactly once.
//
// Integrity (docs/sharding.md): the header carries
//   "digest": {"algorithm":"fnv1a64", "header":"<16 hex>", "cases":"<16 hex>"}
// "header" hashes the compact JSON of the header without "digest", "cases" the bytes of the case
// lines, each with its newline. The reader recomputes both and refuses a shard whose header or any
// case line was changed, added or removed. FNV-1a is a checksum, not a signature: it catches edits,
// truncation and corruption, not someone who recomputes it on purpose.
//
// Bounds, checked before anything is allocated from them: at most kMaxShardCount shards, at most
// kMaxSweepCases cases in a sweep.
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ftmr/io/errors.hpp"

namespace ftmr::io {

inline constexpr long kMaxShardCount = 1000000;     ///< N of --shard K/N
inline constexpr long kMaxSweepCases = 10000000;    ///< cases of one sweep (all shards)

/// The text of a shard file: `header` (an object with "format", "shard" and "cases") with its
/// "digest" added, one line, then `case_lines` (JSON objects with "case"), one per line.
std::string shard_jsonl(nlohmann::json header, const std::vector<std::string>& case_lines);

/// "<prefix>_shard_<K>_of_<N>.jsonl".
std::string shard_file_name(const std::string& prefix, int shard_index, int shard_count);

/// "K/N" (0 <= K < N <= kMaxShardCount, decimal) into *k, *n; BadInput "<flag>: expected K/N ..." otherwise.
void parse_shard_arg(const std::string& text, const std::string& flag, int* k, int* n);

/// A shard file as read, its lines still JSON text (the kind parses them).
struct ShardFile {
  std::filesystem::path file;
  std::string format;                  ///< header "format"
  std::string header;                  ///< the header line
  std::string header_key;              ///< the header without "shard", "cases", "digest" (compact JSON)
  int shard_index = 0, shard_count = 1;
  std::vector<long> indices;           ///< "case" of each case line, in file order
  std::vector<std::string> case_lines; ///< the case lines (JSON objects)
  std::vector<long> line_numbers;      ///< 1-based line of each case line
};

/// Reads a shard file: the header must be an object with a string "format" ending in "-shard",
/// a "shard" {index, count} with 0 <= index < count and an integer "cases" equal to the number
/// of case lines (<= kMaxSweepCases); a "digest" that matches the header and the case lines (file
/// comment); every case line an object with an integer "case" >= 0, case % count == index.
/// BadInput "<file>:<line>: <key>: expected ..." otherwise.
ShardFile read_shard_file(const std::filesystem::path& file);

/// read_shard_file on a stream; `file` names it in the messages (the fuzz target reads from memory).
ShardFile read_shard_stream(std::istream& in, const std::filesystem::path& file);

/// The shard files (*_shard_<K>_of_<N>.jsonl) in `dir`, sorted by name; BadInput if `dir` is
/// not a directory.
std::vector<std::filesystem::path> shard_files(const std::filesystem::path& dir);

/// BadInput unless `shards` (>= 1) are one sweep of `total` cases: one format, equal header
/// keys, one shard count, 0 <= total <= kMaxSweepCases, and every case 0 .. total - 1 exactly once. The message lists the
/// missing cases (and the shards without a file), the duplicates and those out of range.
void check_one_sweep(const std::vector<ShardFile>& shards, long total);

/// "fnv1a64:<16 hex digits>" of the bytes of `file` (FNV-1a, 64 bit), "unreadable" if it cannot
/// be read: recorded in a shard header so that a merge notices an input that changed.
std::string file_digest(const std::filesystem::path& file);

}  // namespace ftmr::io
