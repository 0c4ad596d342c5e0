#include "command.h"

#include "core/error.h"

namespace strata::tools {
std::map<std::string, AnimCommand>& animCommands() {
  static std::map<std::string, AnimCommand> commands;
  return commands;
}

const std::string& optionValue(const char* cmd, const std::vector<std::string>& args, std::size_t& i) {
  if (i + 1 >= args.size()) throw InputError(cmd, "option " + args[i] + " needs a value");
  return args[++i];
}
}  // namespace strata::tools
