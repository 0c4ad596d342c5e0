#include "charts.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"

namespace strata::bench {

namespace fs = std::filesystem;

std::string chartScriptPath() {
  if (const char* env = std::getenv("STRATA_PLOT_CHARTS"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "strata" / "plot_charts.py";
    if (fs::exists(installed, ec)) return installed.string();
  }
  return STRATA_PLOT_CHARTS_SOURCE;
}

namespace {

// Shell-quotes one argument ('...' with embedded quotes escaped).
std::string shellQuoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a command; its stdout and stderr together, and its exit status.
std::pair<int, std::string> runCommand(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, "cannot start: " + cmd};
  std::array<char, 512> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::string lastLine(std::string s) {
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const size_t nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

// CSV field: quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

// The Python that draws: $STRATA_PYTHON, else the first of python3 (PATH) and /usr/bin/python3
// (Debian's, where python3-matplotlib installs; a pyenv or venv python3 first on PATH may
// lack it) whose --check passes. Found once, by checkChartPlotter().
std::string& chartPython() {
  static std::string python;
  return python;
}

void checkChartPlotter() {
  const std::string script = chartScriptPath();
  if (!fs::exists(script)) throw InputError("--charts", "the plotting script " + script + " is missing");
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("STRATA_PYTHON"); env && *env)
    candidates = {env};
  else
    candidates = {"python3", "/usr/bin/python3"};
  std::string why;
  for (const std::string& py : candidates) {
    const auto [rc, out] = runCommand(shellQuoted(py) + " " + shellQuoted(script) + " --check");
    if (rc == 0) {
      chartPython() = py;
      return;
    }
    if (why.empty()) why = out.empty() ? py + " is not installed" : lastLine(out);
  }
  throw InputError("--charts", "cannot draw charts: " + why);
}

std::string fileStem(const std::string& name) {
  std::string s;
  for (unsigned char c : name) s += (std::isalnum(c) || c == '-' || c == '_' || c == '.') ? char(c) : '_';
  return s.empty() ? "scene" : s;
}

std::string writeCharts(const Options& o, const std::string& sceneName, const std::vector<ChartPoint>& points) {
  const std::string stem = fileStem(sceneName);
  const fs::path csv = fs::path(o.chartsDir) / (stem + "_chart_points.csv");
  {
    std::ofstream f(csv);
    if (!f) throw InputError(csv.string(), "cannot write the chart data");
    f << "scene,sweep,point,budget,method,family,supported,time_ms,time_min_ms,time_max_ms,accuracy,pixels,"
         "error_share,full_rmse,exact_share_own,bytes_held,own_bytes,kept_layer_bytes,needed_bytes\n";
    const std::string kind = sweepKind(o);
    for (const ChartPoint& cp : points) {
      const passes::MethodParams mp = paramsAt(o, cp.point);
      for (const tools::MethodResult& r : cp.results) {
        const passes::MethodInfo& info = passes::findMethod(r.method);
        // The budget a method spends at this point (what its curve is drawn over).
        std::string budget = "-";
        if (info.family == "k-buffer" || info.family == "k+-buffer")
          budget = "k=" + std::to_string(mp.k);
        else if (r.method == "ab_fixed")
          budget = "slots=" + std::to_string(mp.slots);
        else if (info.family == "depth peeling")
          budget = "passes<=" + std::to_string(mp.maxPasses);
        else if (r.method == "sbuffer")
          budget = "S=" + std::to_string(mp.counters);
        else if (r.method == "ab_linked")
          budget = "pool=" + std::to_string(mp.poolPerPixel);
        const tools::Accuracy& a = r.accuracy;
        const bool acc = r.supported && a.computed && a.listsCompared && a.pixels > 0;
        const double px = a.pixels ? double(a.pixels) : 1.0;
        f << csvField(sceneName) << "," << kind << "," << csvField(cp.point.label) << "," << budget << "," << r.method
          << "," << info.family << "," << (r.supported ? 1 : 0) << "," << r.totalGpuMs.median << "," << r.totalGpuMs.min
          << "," << r.totalGpuMs.max << "," << (acc ? 1 : 0) << "," << a.pixels << ",";
        if (acc)
          f << 1.0 - double(a.fullExactPixels) / px << "," << a.fullTransparencyError.rmse << ","
            << double(a.exactPixels) / px;
        else
          f << ",,";
        f << "," << r.bytesHeld << "," << r.storageBytes() << "," << r.keptLayerBytes << ","
          << (a.computed ? std::to_string(a.bytesNeeded) : std::string()) << "\n";
      }
    }
    if (!f) throw InputError(csv.string(), "writing the chart data failed");
  }
  if (chartPython().empty()) checkChartPlotter();
  const std::string cmd = shellQuoted(chartPython()) + " " + shellQuoted(chartScriptPath()) + " " +
                          shellQuoted(csv.string()) + " --out " + shellQuoted(o.chartsDir) + " --stem " +
                          shellQuoted(stem);
  const auto [rc, out] = runCommand(cmd);
  std::fputs(out.c_str(), stdout);
  if (rc != 0)
    throw InputError("--charts", "the plotting script failed (exit " + std::to_string(rc) + "): " + lastLine(out) +
                                     "; the chart data is in " + csv.string());
  return csv.string();
}

}  // namespace strata::bench
