// Subcommands of strata-anim register themselves here (one *_cmd.cpp per subcommand).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace strata::tools {

struct AnimCommand {
  std::string summary;
  std::function<int(const std::vector<std::string>& args)> run;  // args after the subcommand
  /// Full usage printed by `strata-anim CMD --help` (empty: the command handles --help itself).
  std::function<std::string()> usage;
};

std::map<std::string, AnimCommand>& animCommands();

/// The value after option args[i] (advancing i past it); InputError(cmd, ...) if there is none.
const std::string& optionValue(const char* cmd, const std::vector<std::string>& args, std::size_t& i);

struct RegisterAnimCommand {
  RegisterAnimCommand(const std::string& name, AnimCommand cmd) { animCommands()[name] = std::move(cmd); }
};

}  // namespace strata::tools
