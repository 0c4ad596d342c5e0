// strata-anim: segment, fit and skin mesh animations. Subcommands live in *_cmd.cpp.
#include <cstdio>
#include <exception>
#include <string>

#include "../cli_options.h"
#include "command.h"
#include "core/error.h"

int main(int argc, char** argv) {
  auto& cmds = strata::tools::animCommands();
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr, "usage: strata-anim <command> [options]\ncommands:\n");
    for (const auto& [name, cmd] : cmds) std::fprintf(stderr, "  %-10s %s\n", name.c_str(), cmd.summary.c_str());
    return argc < 2 ? 2 : 0;
  }
  auto it = cmds.find(argv[1]);
  if (it == cmds.end()) {
    std::fprintf(stderr, "strata-anim: unknown command '%s' (try --help)\n", argv[1]);
    return 2;
  }
  if (it->second.usage)
    for (int i = 2; i < argc; ++i)
      if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
        std::printf("%s", it->second.usage().c_str());
        return 0;
      }
  try {
    return it->second.run(std::vector<std::string>(argv + 2, argv + argc));
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "strata-anim: error: %s\n", strata::tools::cliMessage(e).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "strata-anim: internal error: %s\n", e.what());
    return 3;
  }
}
