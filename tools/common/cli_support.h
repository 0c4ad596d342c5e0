// What vkbench and strata-anim share on the command line: CLI11 set up one way, and one
// rule from exceptions to exit codes (README "Exit codes"):
//   0 ok; 1 an input or capacity problem (strata::Error: a file, a scene, a value the run
//   cannot use, an output path, a method that does not fit); 2 usage (strata::UsageError or a
//   command line CLI11 cannot parse); 3 internal (any other exception: a bug).
#pragma once

#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "core/error.h"
#include "strata_version.h"

namespace strata::cli {

enum ExitCode : int { kOk = 0, kInputProblem = 1, kUsage = 2, kInternal = 3 };

inline const char* version() { return STRATA_VERSION_STRING; }

/// CLI11's help with option descriptions wrapped to fit 100 columns.
class WrappingFormatter : public CLI::Formatter {
 public:
  std::string make_option_desc(const CLI::Option* opt) const override {
    const std::string d = CLI::Formatter::make_option_desc(opt);
    const std::size_t width = 100 - get_column_width();
    std::string out, line;
    std::size_t i = 0;
    while (i < d.size()) {
      const std::size_t sp = d.find(' ', i);
      const std::string word = d.substr(i, sp == std::string::npos ? std::string::npos : sp - i);
      i = sp == std::string::npos ? d.size() : sp + 1;
      if (!line.empty() && line.size() + 1 + word.size() > width) {
        out += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
    }
    return out + line;
  }
};

/// The one set-up of every tool's parser: a repeated option keeps its last value (scripts
/// append overrides: tools/setup/bench.sh "$@"), `--opt value` and `--opt=value` both
/// parse (CLI11), help says "usage:", and unknown arguments are collected so that the tool
/// names the first one itself ("--frame: unknown option").
inline void configure(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  auto fmt = std::make_shared<WrappingFormatter>();
  fmt->label("Usage", "usage");
  fmt->column_width(34);
  app.formatter(fmt);
  app.allow_extras();
}

/// Parses argv. Returns false when the run should end now with exit 0 (help was printed);
/// throws UsageError for a command line that does not parse (also for an InputError thrown
/// by an option's callback while parsing: the value given is the problem). `versionFlag` (when given) is
/// checked here too: its version line printed, false returned.
inline bool parse(CLI::App& app, int argc, const char* const* argv, const CLI::Option* versionFlag = nullptr) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return false;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return false;
  } catch (const CLI::ParseError& e) {
    throw UsageError("command line", std::string(e.what()) + " (see --help)");
  } catch (const UsageError&) {
    throw;
  } catch (const InputError& e) {  // a value an option's callback refused: the command line's fault
    throw UsageError(tools::cliSource(e), e.problem());
  }
  if (versionFlag && versionFlag->count() > 0) {
    std::printf("%s %s\n", app.get_name().c_str(), version());
    return false;
  }
  const std::vector<std::string> extra = app.remaining(true);
  if (!extra.empty()) {
    const std::string& x = extra.front();
    if (!x.empty() && x[0] == '-') throw UsageError(x, "unknown option (see --help)");
    throw UsageError(x, "unexpected argument (see --help)");
  }
  return true;
}

/// Runs `body` (returning the exit code) and turns what it throws into one message on
/// stderr, "<tool>: error: ...", and the exit code of the table above.
template <class Body>
int guardedMain(const char* tool, Body&& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kUsage;
  } catch (const Error& e) {  // a library parameter is named by the option that sets it
    std::fprintf(stderr, "%s: error: %s\n", tool, tools::cliMessage(e).c_str());
    return kInputProblem;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", tool, e.what());
    return kInternal;
  }
}

}  // namespace strata::cli
