// Subcommands of strata-anim register themselves here (one *_cmd.cpp per subcommand).
//
// Adding a command: a new *_cmd.cpp (tools/anim/CMakeLists.txt globs them) with
//   std::function<int()> defineX(CLI::App& cmd) {       // declare the options (CLI11)
//     auto o = std::make_shared<XOptions>();             // what the options fill
//     cmd.add_option("--in", o->in, "what it is")->type_name("FILE");
//     return [o] { return runX(*o); };                   // runs after a successful parse
//   }
//   const strata::tools::RegisterAnimCommand reg("x", {"one-line summary", defineX});
// `strata-anim x --help` then lists the options; a bad value is a UsageError (exit 2),
// a bad input file an InputError (exit 1): README "Exit codes".
#pragma once

#include <functional>
#include <map>
#include <string>

namespace CLI {
class App;
}

namespace strata::tools {

struct AnimCommand {
  std::string summary;
  /// Declares the command's options on its CLI11 subcommand and returns what runs after the
  /// command line parsed (returning the exit code).
  std::function<std::function<int()>(CLI::App& cmd)> define;
};

std::map<std::string, AnimCommand>& animCommands();

struct RegisterAnimCommand {
  RegisterAnimCommand(const std::string& name, AnimCommand cmd) { animCommands()[name] = std::move(cmd); }
};

}  // namespace strata::tools
