// strata-view --script FILE: camera and key events replayed in order, for tests and demos.
// One command a line, '#' starts a comment:
//   frames N          render N frames before the next command
//   ticks N           run N iterations of the event loop (rendered or not: a minimised
//                     window renders nothing)
//   orbit DX DY       a left-button drag by (DX, DY) pixels
//   pan DX DY         a right-button drag
//   zoom STEPS        scroll-wheel steps (positive: closer)
//   key NAME          a key press: a letter, digit, "space", "right", "left", "escape", "f1",
//                     optionally "shift+"NAME
//   method NAME       pick a method of the registry
//   effect NAME[:N]   pick an effect (oit, layer:N, heat:N, coplanar, ...)
//   param NAME VALUE  k, slots, counters, pool, passes, coplanar-slots, max-resolve
//   resize W H        resize the window
//   minimise | restore
//   close             ask the window to close (the frame in flight is finished first)
#pragma once

#include <string>
#include <vector>

namespace strata::view {

struct ScriptCommand {
  std::string op;
  std::vector<std::string> args;
  std::string where;  // "FILE:LINE", for messages
};

/// Parses a script; throws InputError("FILE:LINE", ...) for an unknown command or a wrong
/// number of arguments, InputError(FILE, ...) when it cannot be read.
std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& source);
std::vector<ScriptCommand> loadScript(const std::string& path);

}  // namespace strata::view
