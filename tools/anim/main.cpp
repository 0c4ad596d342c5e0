// strata-anim: segment, fit and skin mesh animations. Subcommands live in *_cmd.cpp
// (command.h says how to add one); the command line is CLI11's (tools/common/cli_support.h).
#include <cstdio>
#include <map>
#include <string>

#include "cli_support.h"
#include "command.h"
#include "core/error.h"

int main(int argc, char** argv) {
  return strata::cli::guardedMain("strata-anim", [&]() -> int {
    CLI::App app{"strata-anim: segment, fit and skin mesh animations (thesis ch. 3 and 4).", "strata-anim"};
    strata::cli::configure(app);
    app.require_subcommand(0, 1);
    app.footer(
        "strata-anim COMMAND --help lists a command's options. Exit codes: 0 ok, 1 input problem, 2 usage, "
        "3 internal error.");
    const CLI::Option* versionFlag = app.add_flag("--version")->description("print the version and exit");
    std::map<std::string, std::function<int()>> runs;
    for (const auto& [name, cmd] : strata::tools::animCommands()) {
      CLI::App* sub = app.add_subcommand(name, cmd.summary);
      runs[name] = cmd.define(*sub);
    }
    if (argc < 2) throw strata::UsageError("command line", "no command given (see strata-anim --help)");
    if (argv[1][0] != '-' && !runs.count(argv[1]))
      throw strata::UsageError("command line", std::string("unknown command '") + argv[1] + "' (see --help)");
    if (!strata::cli::parse(app, argc, argv, versionFlag)) return 0;
    for (const CLI::App* sub : app.get_subcommands()) return runs.at(sub->get_name())();
    throw strata::UsageError("command line", "no command given (see strata-anim --help)");
  });
}
