// The shard-file layer of the sharded sweeps (include/ftmr/io/shard_io.hpp).
#include "ftmr/io/shard_io.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

namespace ftmr::io {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// FNV-1a 64 over bytes, continuing from `h` (start: the offset basis).
constexpr std::uint64_t kFnvBasis = 14695981039346656037ULL;
std::uint64_t fnv1a(std::uint64_t h, std::string_view bytes) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;  // FNV-1a 64 prime
  }
  return h;
}

std::string hex16(std::uint64_t h) {
  char out[20];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

constexpr const char* kDigestAlgorithm = "fnv1a64";

}  // namespace

std::string shard_jsonl(json header, const std::vector<std::string>& case_lines) {
  header.erase("digest");
  std::uint64_t cases = kFnvBasis;
  for (const std::string& line : case_lines) cases = fnv1a(fnv1a(cases, line), "\n");
  const std::string header_digest = hex16(fnv1a(kFnvBasis, header.dump()));  // the header without "digest"
  header["digest"] = {{"algorithm", kDigestAlgorithm}, {"header", header_digest}, {"cases", hex16(cases)}};
  std::string out = header.dump() + "\n";
  for (const std::string& line : case_lines) out += line + "\n";
  return out;
}

std::string shard_file_name(const std::string& prefix, int shard_index, int shard_count) {
  return prefix + "_shard_" + std::to_string(shard_index) + "_of_" + std::to_string(shard_count) + ".jsonl";
}

void parse_shard_arg(const std::string& s, const std::string& flag, int* k, int* n) {
  static const std::regex re("([0-9]{1,9})/([0-9]{1,9})");
  std::smatch m;
  const std::string cond = "K/N with integers 0 <= K < N";
  if (!std::regex_match(s, m, re)) throw BadInput(flag + ": expected " + cond + ", got '" + s + "'");
  *k = std::stoi(m[1].str());
  *n = std::stoi(m[2].str());
  if (*n < 1 || *k >= *n) throw BadInput(flag + ": expected " + cond + ", got '" + s + "'");
  if (*n > kMaxShardCount)
    throw BadInput(flag + ": expected at most " + std::to_string(kMaxShardCount) + " shards, got '" + s + "'");
}

ShardFile read_shard_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw BadInput(file.string() + ": expected a readable shard file");
  return read_shard_stream(in, file);
}

ShardFile read_shard_stream(std::istream& in, const fs::path& file) {
  ShardFile s;
  s.file = file;
  std::string where = file.string() + ":1";
  auto fail = [&](const std::string& key, const std::string& cond) {
    throw BadInput(where + ": " + key + ": expected " + cond);
  };
  auto parse = [&](const std::string& text) {
    try {
      return json::parse(text);
    } catch (const json::exception& e) {  // parse_error, and out_of_range 406 (a number that overflows a double)
      throw BadInput(where + ": expected one JSON object per line (" + e.what() + ")");
    }
  };
  std::string line;
  if (!std::getline(in, line)) throw BadInput(where + ": expected the shard header, got an empty file");
  json h = parse(line);
  if (!h.is_object()) fail("header", "a JSON object");
  if (!h.contains("format") || !h["format"].is_string()) fail("format", "a string \"ftmr-<kind>-shard\"");
  s.format = h["format"].get<std::string>();
  if (s.format.size() < 6 || s.format.compare(s.format.size() - 6, 6, "-shard") != 0)
    fail("format", "\"ftmr-<kind>-shard\" (not a shard file), got \"" + s.format + "\"");
  if (!h.contains("shard") || !h["shard"].is_object()) fail("shard", "an object {index, count}");
  const json& sh = h["shard"];
  if (!sh.contains("index") || !sh["index"].is_number_integer() || !sh.contains("count") ||
      !sh["count"].is_number_integer())
    fail("shard", "integers index and count");
  const long long k = sh["index"].get<long long>(), n = sh["count"].get<long long>();
  if (n < 1 || n > kMaxShardCount || k < 0 || k >= n)
    fail("shard", "0 <= index < count <= " + std::to_string(kMaxShardCount));
  s.shard_index = static_cast<int>(k);
  s.shard_count = static_cast<int>(n);
  if (!h.contains("cases") || !h["cases"].is_number_integer()) fail("cases", "an integer (case lines)");
  const long long n_cases = h["cases"].get<long long>();
  if (n_cases < 0 || n_cases > kMaxSweepCases) fail("cases", "0 .. " + std::to_string(kMaxSweepCases));
  const char* const digest_cond =
      "an object {algorithm:\"fnv1a64\", header, cases} (shards written by this version of ftmr carry one; "
      "re-run the shard if it is older)";
  if (!h.contains("digest") || !h["digest"].is_object()) fail("digest", digest_cond);
  const json& dg = h["digest"];
  for (const char* k : {"algorithm", "header", "cases"})
    if (!dg.contains(k) || !dg[k].is_string()) fail("digest", digest_cond);
  if (dg["algorithm"] != kDigestAlgorithm) fail("digest.algorithm", std::string("\"") + kDigestAlgorithm + "\"");
  const std::string want_cases = dg["cases"].get<std::string>();
  {
    json bare = h;
    bare.erase("digest");
    if (hex16(fnv1a(kFnvBasis, bare.dump())) != dg["header"].get<std::string>())
      fail("digest.header", "the digest of this header (the header was changed after it was written)");
  }
  s.header = line;
  json key = h;
  key.erase("shard");
  key.erase("cases");
  key.erase("digest");
  s.header_key = key.dump();
  std::uint64_t cases_digest = kFnvBasis;
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    where = file.string() + ":" + std::to_string(lineno);
    if (line.empty()) continue;
    cases_digest = fnv1a(fnv1a(cases_digest, line), "\n");
    if (static_cast<long long>(s.case_lines.size()) >= n_cases)
      fail("case", "at most " + std::to_string(n_cases) + " case lines (header \"cases\")");
    const json c = parse(line);
    if (!c.is_object() || !c.contains("case") || !c["case"].is_number_integer()) fail("case", "an integer");
    const long long idx = c["case"].get<long long>();
    if (idx < 0 || idx % n != k)
      fail("case", "an index i >= 0 of shard " + std::to_string(k) + "/" + std::to_string(n) + " (i % " +
                       std::to_string(n) + " == " + std::to_string(k) + "), got " + std::to_string(idx));
    s.indices.push_back(static_cast<long>(idx));
    s.case_lines.push_back(line);
    s.line_numbers.push_back(lineno);
  }
  if (static_cast<long long>(s.case_lines.size()) != n_cases)
    throw BadInput(file.string() + ": expected " + std::to_string(n_cases) + " case lines (header \"cases\"), got " +
                   std::to_string(s.case_lines.size()) + " (truncated file?)");
  if (hex16(cases_digest) != want_cases)
    throw BadInput(file.string() + ": digest.cases: expected the digest of the case lines (a case line was changed "
                   "after the shard was written: re-run the shard)");
  return s;
}

std::vector<fs::path> shard_files(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw BadInput(dir.string() + ": expected a directory of shard files");
  static const std::regex re(".+_shard_[0-9]+_of_[0-9]+\\.jsonl");
  std::vector<fs::path> v;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), re)) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

namespace {

std::string list_of(const std::vector<long>& v) {
  std::ostringstream s;
  const size_t show = std::min<size_t>(v.size(), 20);
  for (size_t i = 0; i < show; ++i) s << (i ? ", " : "") << v[i];
  if (v.size() > show) s << ", ... (" << v.size() << " in all)";
  return s.str();
}

}  // namespace

void check_one_sweep(const std::vector<ShardFile>& shards, long total) {
  if (shards.empty()) throw BadInput("DIR: expected at least one shard file (<kind>_shard_K_of_N.jsonl), got none");
  const ShardFile& first = shards.front();
  if (total < 0 || total > kMaxSweepCases)
    throw BadInput(first.file.string() + ":1: total_cases: expected 0 .. " + std::to_string(kMaxSweepCases) +
                   ", got " + std::to_string(total));
  std::set<int> seen_shards;
  std::vector<int> count(static_cast<size_t>(total), 0);
  std::vector<long> out_of_range;
  for (const ShardFile& s : shards) {
    if (s.format != first.format)
      throw BadInput(s.file.string() + ": expected a \"" + first.format + "\" file as " + first.file.string() +
                     " (one sweep per merge), got \"" + s.format + "\"");
    if (s.header_key != first.header_key)
      throw BadInput(s.file.string() + ": expected the sweep of " + first.file.string() +
                     " (same inputs, options and layout), got a different header");
    if (s.shard_count != first.shard_count)
      throw BadInput(s.file.string() + ": expected shard count " + std::to_string(first.shard_count) + " as " +
                     first.file.string() + ", got " + std::to_string(s.shard_count));
    seen_shards.insert(s.shard_index);
    for (long i : s.indices) {
      if (i < 0 || i >= total) out_of_range.push_back(i);
      else ++count[static_cast<size_t>(i)];
    }
  }
  std::vector<long> missing, duplicate;
  for (long i = 0; i < total; ++i) {
    if (count[static_cast<size_t>(i)] == 0) missing.push_back(i);
    if (count[static_cast<size_t>(i)] > 1) duplicate.push_back(i);
  }
  if (missing.empty() && duplicate.empty() && out_of_range.empty()) return;
  std::sort(out_of_range.begin(), out_of_range.end());
  std::ostringstream m;
  m << "cases of the sweep (" << total << " in all, " << first.shard_count << " shards, " << seen_shards.size()
    << " found): expected each exactly once";
  if (!missing.empty()) {
    m << "; missing " << missing.size() << ": " << list_of(missing);
    std::vector<long> absent;  // the first 20 only: shard_count may be large
    long n_absent = 0;
    for (int k = 0; k < first.shard_count; ++k)
      if (!seen_shards.count(k) && ++n_absent <= 20) absent.push_back(k);
    if (n_absent > 0)
      m << " (shards without a file: " << list_of(absent)
        << (n_absent > 20 ? ", ... (" + std::to_string(n_absent) + " in all)" : std::string()) << ")";
  }
  if (!duplicate.empty()) m << "; duplicate " << duplicate.size() << ": " << list_of(duplicate);
  if (!out_of_range.empty()) m << "; out of range: " << list_of(out_of_range);
  throw BadInput(m.str());
}

std::string file_digest(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "unreadable";
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  char buf[65536];
  while (in) {
    in.read(buf, sizeof buf);
    const std::streamsize got = in.gcount();
    for (std::streamsize i = 0; i < got; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ULL;  // FNV-1a 64 prime
    }
  }
  if (in.bad()) return "unreadable";
  char out[32];
  std::snprintf(out, sizeof out, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace ftmr::io
