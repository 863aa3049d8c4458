// Whole-file writes that never leave a partial file under the final name.
//
//   egads::WriteFileAtomically("run/config.json", j.dump(2));
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "egads/common/error.h"

namespace egads {

// Writes text to path.tmp, then renames it to path; IoError names the file
// that could not be written.
inline void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw IoError(tmp, "a writable file");
    out << text;
    out.flush();
    if (!out) throw IoError(tmp, "a complete write", "write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(path, "a writable file", ec.message());
}

// create_directories with an IoError that names the directory and what it
// is for (a run directory, the frames of an evaluation, ...).
inline void CreateDirectories(const std::string& path, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw IoError(path, "a directory that can be created (" + what + ")", ec.message());
}

}  // namespace egads
