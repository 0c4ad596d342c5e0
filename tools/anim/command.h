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
};

std::map<std::string, AnimCommand>& animCommands();

struct RegisterAnimCommand {
  RegisterAnimCommand(const std::string& name, AnimCommand cmd) { animCommands()[name] = std::move(cmd); }
};

}  // namespace strata::tools
