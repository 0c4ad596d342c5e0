// The command-line option behind each library parameter. The engine and the passes name
// the parameter in their errors (strata::ParameterError: "MethodParams::k", "method"), not
// a tool's flag; the tools print the option the user typed instead (cliMessage).
#pragma once

#include <exception>
#include <string>
#include <utility>

#include "core/parameter_error.h"

namespace strata::tools {

/// The option of `parameter` ("MethodParams::k" -> "--k"); the parameter itself if no option sets it.
inline std::string optionFor(const std::string& parameter) {
  static const std::pair<const char*, const char*> kOptions[] = {
      {"MethodParams::k", "--k"},
      {"MethodParams::maxResolve", "--max-resolve"},
      {"MethodParams::counters", "--counters"},
      {"MethodParams::counterTile", "--counter-tile"},
      {"MethodParams::poolPerPixel", "--pool"},
      {"MethodParams::effect", "--effect"},
      {"MethodParams::maxPasses", "--max-passes"},
      {"MethodParams::coplanarSlots", "--coplanar-slots"},
      {"MethodParams::buckets", "--buckets"},
      {"MethodParams::peelComposite", "--peel-composite"},
      {"MethodParams::culling", "--culling"},
      {"method", "--methods"},
      {"clusters", "--clusters"},
      {"h", "--h"},
      {"feature", "--feature"},
      {"partitioning", "--method"},
  };
  for (const auto& [param, option] : kOptions)
    if (parameter == param) return option;
  return parameter;
}

/// The source an InputError is reported under on the command line: a ParameterError's
/// option, else the error's own source.
inline std::string cliSource(const InputError& e) {
  return dynamic_cast<const ParameterError*>(&e) ? optionFor(e.source()) : e.source();
}

/// e.what(), a ParameterError's parameter replaced by its option.
inline std::string cliMessage(const std::exception& e) {
  if (const auto* p = dynamic_cast<const ParameterError*>(&e)) return optionFor(p->source()) + ": " + p->problem();
  return e.what();
}

}  // namespace strata::tools
