// vkbench as a library: the whole tool behind one call, so that its main() is a few lines
// and a test (or another program) can run it in-process.
//   options (options.h) -> plan (sweep.h) -> runs (run.h) -> reports (report.h, charts.h,
//   tables.h)
#pragma once

#include "options.h"

namespace strata::bench {

/// Runs vkbench with parsed options; returns the exit code of a finished run (0, or 1 for a
/// method that did not fit, a wrong trim variant, validation messages). Input and capacity
/// problems throw strata::Error (exit 1), usage problems UsageError (exit 2).
int runVkbench(Options o);

/// main(): parse, run, and map every exception to its exit code (tools/common/cli_support.h).
int vkbenchMain(int argc, const char* const* argv);

}  // namespace strata::bench
