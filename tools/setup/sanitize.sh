#!/usr/bin/env bash
# Builds strata with AddressSanitizer + UndefinedBehaviorSanitizer (STRATA_SANITIZE=ON, gcc)
# into build-asan/ and runs the whole test suite there, GPU tests included.
#
#   bash tools/setup/sanitize.sh [ctest arguments]     e.g. -L unit, -R NoSilentLoss
#
# Any sanitizer report fails the test it occurs in: ASan errors and leaks exit non-zero,
# UBSan halts on the first report. The only suppression is tools/setup/lsan.supp, the
# Vulkan driver's own process-lifetime allocations: a sanitizer build keeps the driver
# mapped until exit (engine/gpu/context.cpp, STRATA_KEEP_VULKAN_DRIVERS), since an unloaded
# module's frames cannot be named, so they could not be suppressed by name. The embed test links its program against the installed
# sanitizer build (the -fsanitize flags are exported with the targets).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${STRATA_ASAN_BUILD_DIR:-$root/build-asan}"
bash "$root/tools/setup/deps.sh"
# -O1 with line tables only: the usual optimisation level for ASan (full reports, readable
# stacks), and quicker to compile than RelWithDebInfo's -O2 -g on 2 cores.
STRATA_BUILD_DIR="$build" bash "$root/tools/setup/build.sh" -DSTRATA_SANITIZE=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$root/tools/setup/lsan.supp:print_suppressions=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$build/xdg}"
mkdir -p "$XDG_RUNTIME_DIR"
# Sanitized code runs 2-5x slower: give every test 5 times its usual time.
ctest --test-dir "$build" -j "${STRATA_JOBS:-2}" --output-on-failure --timeout 1500 "$@"
