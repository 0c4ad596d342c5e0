// The one rule for output paths of every tool (vkbench --json/--csv/--png/--dot/--charts,
// strata-anim --out/--png): checked, and created, before any work, so that a run never
// computes for minutes and then loses its results to an unwritable path. Missing parent
// folders are created; an output that cannot be written is an InputError naming it.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <system_error>

#include "core/error.h"

namespace strata {

/// Creates `dir` (and its parents) if needed and checks that a file can be written in it.
inline void prepareOutputDir(const std::string& dir, const std::string& what = "output folder") {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError(dir, what + " exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "cannot create the " + what + " (" + ec.message() + ")");
  const fs::path probe = fs::path(dir) / (".strata-write-test-" + std::to_string(getpid()));
  {
    std::ofstream f(probe);
    if (!f) throw InputError(dir, "cannot write in the " + what + " (permission denied or read-only)");
  }
  fs::remove(probe, ec);
}

/// Checks an output file: its extension is one of `extensions` (any case; none given: any),
/// its folder exists or can be created, and the file can be written (an existing file is
/// left as it is; a file created by the check is removed again).
inline void prepareOutputFile(const std::string& path, std::initializer_list<const char*> extensions = {},
                              const std::string& what = "output file") {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("(empty path)", "the " + what + " needs a path");
  if (extensions.size() != 0) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    bool ok = false;
    std::string list;
    for (const char* e : extensions) {
      ok = ok || ext == e;
      list += std::string(list.empty() ? "" : " or ") + e;
    }
    if (!ok) throw InputError(path, "the " + what + " must end in " + list);
  }
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "the " + what + " is a folder");
  const fs::path parent = fs::absolute(path, ec).parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw InputError(path, "cannot create its folder " + parent.string() + " (" + ec.message() + ")");
  const bool existed = fs::exists(path, ec);
  {
    std::ofstream f(path, std::ios::app);
    if (!f) throw InputError(path, "cannot write the " + what + " (permission denied or read-only)");
  }
  if (!existed) fs::remove(path, ec);
}

}  // namespace strata
