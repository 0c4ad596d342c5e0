// Shared harness of the libFuzzer targets (tests/fuzz/README.md). A target feeds the bytes
// to one loader; a strata::Error (InputError, DeviceLimitError) is the loader refusing the
// input with a message, which is the expected outcome for broken input. Anything else -- a
// crash, a sanitizer report, an uncaught std:: exception (bad_alloc, out_of_range, a JSON
// library exception), an allocation over libFuzzer's -malloc_limit_mb -- is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace strata::fuzz {

/// A scratch folder of this process (loaders that take a path get their input there).
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("STRATA_FUZZ_TMP");
    std::filesystem::path d = std::filesystem::path(base ? base : "/tmp") / ("strata-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string writeScratch(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = scratchDir() / name;
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

/// Runs `load`; a strata::Error is a refusal (fine), everything else propagates (a finding).
/// A refusal must name what it refuses: an empty message is a finding too.
/// With STRATA_FUZZ_VERBOSE set (the replay tests), prints the outcome: "loaded" or
/// "refused: <message>".
template <class F>
void expectLoadOrRefusal(F&& load) {
  static const bool verbose = std::getenv("STRATA_FUZZ_VERBOSE") != nullptr;
  try {
    load();
    if (verbose) std::printf("  -> loaded\n");
  } catch (const strata::Error& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
    if (verbose) std::printf("  -> refused: %s\n", e.what());
  }
}

}  // namespace strata::fuzz
