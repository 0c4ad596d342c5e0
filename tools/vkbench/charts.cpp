#include "charts.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace strata::tools {
namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
constexpr double kW = 720, kH = 440, kLeft = 80, kRight = 180, kTop = 50, kBottom = 60;

std::string header(const std::string& title) {
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" font-family=\"Helvetica,Arial,sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kW / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" << title << "</text>\n";
  return o.str();
}

}  // namespace

std::string accuracyTimeChart(const std::vector<MethodResult>& results, const std::string& title) {
  std::ostringstream o;
  o << header(title);
  double lo = 1e30, hi = 0;
  for (const auto& r : results)
    if (r.supported && r.totalGpuMs.median > 0)
      lo = std::min(lo, r.totalGpuMs.median), hi = std::max(hi, r.totalGpuMs.median);
  if (hi <= 0) return o.str() + "</svg>\n";
  const double l0 = std::floor(std::log10(lo)), l1 = std::max(std::ceil(std::log10(hi)), l0 + 1);
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto X = [&](double ms) { return kLeft + (std::log10(ms) - l0) / (l1 - l0) * pw; };
  auto Y = [&](double share) { return kTop + (1.0 - share) * ph; };
  o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (double e = l0; e <= l1; e += 1) {
    o << "<line x1=\"" << X(std::pow(10, e)) << "\" y1=\"" << kTop << "\" x2=\"" << X(std::pow(10, e)) << "\" y2=\""
      << kTop + ph << "\" stroke=\"#ddd\"/>\n<text x=\"" << X(std::pow(10, e)) << "\" y=\"" << kTop + ph + 16
      << "\" text-anchor=\"middle\">" << std::pow(10, e) << "</text>\n";
  }
  for (int k = 0; k <= 4; ++k) {
    const double s = k / 4.0;
    o << "<line x1=\"" << kLeft << "\" y1=\"" << Y(s) << "\" x2=\"" << kLeft + pw << "\" y2=\"" << Y(s)
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << kLeft - 6 << "\" y=\"" << Y(s) + 4 << "\" text-anchor=\"end\">"
      << static_cast<int>(s * 100) << "%</text>\n";
  }
  o << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kH - 18
    << "\" text-anchor=\"middle\">median GPU ms per frame (log)</text>\n"
    << "<text transform=\"translate(20," << kTop + ph / 2
    << ") rotate(-90)\" text-anchor=\"middle\">pixels exactly right</text>\n";
  int i = 0;
  for (const auto& r : results) {
    if (!r.supported) continue;
    const char* c = kPalette[i % 8];
    const double share = r.accuracy.pixels ? double(r.accuracy.exactPixels) / double(r.accuracy.pixels) : 0.0;
    o << "<circle cx=\"" << X(r.totalGpuMs.median) << "\" cy=\"" << Y(share) << "\" r=\"6\" fill=\"" << c << "\"/>\n"
      << "<rect x=\"" << kW - kRight + 20 << "\" y=\"" << kTop + 18 * i << "\" width=\"10\" height=\"10\" fill=\"" << c
      << "\"/><text x=\"" << kW - kRight + 36 << "\" y=\"" << kTop + 18 * i + 10 << "\">" << r.method << "</text>\n";
    ++i;
  }
  return o.str() + "</svg>\n";
}

std::string memoryChart(const std::vector<MethodResult>& results, const std::string& title) {
  std::ostringstream o;
  o << header(title);
  double hi = 1;
  std::vector<const MethodResult*> rs;
  for (const auto& r : results)
    if (r.supported) {
      rs.push_back(&r);
      hi = std::max({hi, double(r.bytesHeld), double(r.accuracy.bytesNeeded)});
    }
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  const double mib = hi / (1024.0 * 1024.0);
  o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double y = kTop + ph - ph * k / 4.0;
    o << "<line x1=\"" << kLeft << "\" y1=\"" << y << "\" x2=\"" << kLeft + pw << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << kLeft - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << std::round(mib * k / 4.0 * 10) / 10 << "</text>\n";
  }
  o << "<text transform=\"translate(20," << kTop + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">MiB</text>\n";
  const double slot = rs.empty() ? pw : pw / rs.size();
  for (size_t i = 0; i < rs.size(); ++i) {
    const double x = kLeft + slot * i + slot * 0.15, bw = slot * 0.33;
    const double ha = ph * double(rs[i]->bytesHeld) / hi, hn = ph * double(rs[i]->accuracy.bytesNeeded) / hi;
    o << "<rect x=\"" << x << "\" y=\"" << kTop + ph - ha << "\" width=\"" << bw << "\" height=\"" << ha
      << "\" fill=\"#1f77b4\"/>\n<rect x=\"" << x + bw << "\" y=\"" << kTop + ph - hn << "\" width=\"" << bw
      << "\" height=\"" << hn << "\" fill=\"#ff7f0e\"/>\n<text x=\"" << x + bw << "\" y=\"" << kTop + ph + 16
      << "\" text-anchor=\"middle\">" << rs[i]->method << "</text>\n";
  }
  o << "<rect x=\"" << kW - kRight + 20 << "\" y=\"" << kTop
    << "\" width=\"10\" height=\"10\" fill=\"#1f77b4\"/><text x=\"" << kW - kRight + 36 << "\" y=\"" << kTop + 10
    << "\">allocated</text>\n<rect x=\"" << kW - kRight + 20 << "\" y=\"" << kTop + 18
    << "\" width=\"10\" height=\"10\" fill=\"#ff7f0e\"/><text x=\"" << kW - kRight + 36 << "\" y=\"" << kTop + 28
    << "\">needed</text>\n";
  return o.str() + "</svg>\n";
}

}  // namespace strata::tools

namespace strata::tools {

std::string sweepChart(const std::vector<std::string>& labels, const std::vector<std::vector<MethodResult>>& points,
                       SweepMetric metric, const std::string& title) {
  std::ostringstream o;
  o << header(title);
  auto value = [&](const MethodResult& r) {
    return metric == SweepMetric::TimeMs ? r.totalGpuMs.median : double(r.bytesHeld) / (1024.0 * 1024.0);
  };
  std::vector<std::string> methods;
  double hi = 0;
  for (const auto& pt : points)
    for (const auto& r : pt) {
      if (!r.supported) continue;
      hi = std::max(hi, value(r));
      if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
    }
  if (hi <= 0 || points.empty()) return o.str() + "</svg>\n";
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  const double n = static_cast<double>(std::max<size_t>(points.size() - 1, 1));
  auto X = [&](size_t i) { return kLeft + pw * (points.size() == 1 ? 0.5 : double(i) / n); };
  auto Y = [&](double v) { return kTop + ph - ph * v / hi; };
  o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double v = hi * k / 4.0;
    o << "<line x1=\"" << kLeft << "\" y1=\"" << Y(v) << "\" x2=\"" << kLeft + pw << "\" y2=\"" << Y(v)
      << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 6 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">"
      << std::round(v * 10) / 10 << "</text>\n";
  }
  for (size_t i = 0; i < labels.size() && i < points.size(); ++i)
    o << "<text x=\"" << X(i) << "\" y=\"" << kTop + ph + 16 << "\" text-anchor=\"middle\" font-size=\"10\">"
      << labels[i] << "</text>\n";
  o << "<text transform=\"translate(20," << kTop + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << (metric == SweepMetric::TimeMs ? "median GPU ms per frame" : "MiB allocated") << "</text>\n";
  for (size_t m = 0; m < methods.size(); ++m) {
    const char* c = kPalette[m % 8];
    std::ostringstream path;
    bool first = true;
    for (size_t i = 0; i < points.size(); ++i)
      for (const auto& r : points[i])
        if (r.supported && r.method == methods[m]) {
          path << (first ? "M" : " L") << X(i) << " " << Y(value(r));
          o << "<circle cx=\"" << X(i) << "\" cy=\"" << Y(value(r)) << "\" r=\"3\" fill=\"" << c << "\"/>\n";
          first = false;
        }
    if (!first) o << "<path d=\"" << path.str() << "\" fill=\"none\" stroke=\"" << c << "\" stroke-width=\"2\"/>\n";
    o << "<rect x=\"" << kW - kRight + 20 << "\" y=\"" << kTop + 18 * m << "\" width=\"10\" height=\"10\" fill=\"" << c
      << "\"/><text x=\"" << kW - kRight + 36 << "\" y=\"" << kTop + 18 * m + 10 << "\">" << methods[m] << "</text>\n";
  }
  return o.str() + "</svg>\n";
}

}  // namespace strata::tools
