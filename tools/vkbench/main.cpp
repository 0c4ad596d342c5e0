// vkbench: compares multi-fragment methods side by side on one scene, in one process.
// `vkbench --help` lists the options; the tool is the library strata_bench (lib/app.h).
#include "app.h"

int main(int argc, char** argv) { return strata::bench::vkbenchMain(argc, argv); }
