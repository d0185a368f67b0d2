#include <filesystem>
#include <fstream>
#include <sstream>

#include "ftmr/import/import_error.hpp"

namespace ftmr::import {

std::string read_import_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw ImportError(path + ": cannot open for reading: no such file");
  if (!std::filesystem::is_regular_file(st)) throw ImportError(path + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ImportError(path + ": cannot read its size: " + ec.message());
  if (size > kMaxImportFileBytes)
    throw ImportError(path + ": " + std::to_string(size) + " bytes; an imported file is at most " +
                      std::to_string(kMaxImportFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImportError(path + ": cannot open for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw ImportError(path + ": read error");
  return buf.str();
}

}  // namespace ftmr::import
