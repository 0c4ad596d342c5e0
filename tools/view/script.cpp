#include "script.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"

namespace strata::view {

std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& source) {
  // Command -> number of arguments.
  static const std::map<std::string, size_t> kArity = {
      {"frames", 1}, {"ticks", 1}, {"orbit", 2},  {"pan", 2},      {"zoom", 1},    {"key", 1},   {"method", 1},
      {"effect", 1}, {"param", 2}, {"resize", 2}, {"minimise", 0}, {"restore", 0}, {"close", 0},
  };
  static const char* kNumeric[] = {"frames", "ticks", "orbit", "pan", "zoom", "resize"};
  std::vector<ScriptCommand> out;
  std::stringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::stringstream words(line);
    ScriptCommand c;
    c.where = source + ":" + std::to_string(n);
    if (!(words >> c.op)) continue;
    for (std::string w; words >> w;) c.args.push_back(w);
    const auto it = kArity.find(c.op);
    if (it == kArity.end()) {
      std::string known;
      for (const auto& [k, v] : kArity) known += (known.empty() ? "" : ", ") + k;
      throw InputError(c.where, "unknown command '" + c.op + "' (known: " + known + ")");
    }
    if (c.args.size() != it->second)
      throw InputError(c.where, "'" + c.op + "' takes " + std::to_string(it->second) + " argument(s), got " +
                                    std::to_string(c.args.size()));
    for (const char* numeric : kNumeric) {
      if (c.op != numeric) continue;
      for (const std::string& a : c.args) {
        char* end = nullptr;
        const double v = std::strtod(a.c_str(), &end);
        if (a.empty() || *end || !std::isfinite(v))
          throw InputError(c.where, "'" + c.op + "': '" + a + "' is not a number");
        const bool count = c.op == "frames" || c.op == "ticks" || c.op == "resize";
        if (count && (v < 0 || v != std::floor(v) || v > 1e6))
          throw InputError(c.where, "'" + c.op + "': '" + a + "' is not a count");
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<ScriptCommand> loadScript(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot read the script");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseScript(ss.str(), path);
}

}  // namespace strata::view
