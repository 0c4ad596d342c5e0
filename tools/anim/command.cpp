#include "command.h"

namespace strata::tools {
std::map<std::string, AnimCommand>& animCommands() {
  static std::map<std::string, AnimCommand> commands;
  return commands;
}
}  // namespace strata::tools
