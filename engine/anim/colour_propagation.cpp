#include "anim/colour_propagation.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

#include "core/error.h"

namespace strata::anim {

const std::array<Rgb, 12>& hueWheel() {
  static const std::array<Rgb, 12> wheel = {{
      {1.0f, 1.0f, 0.0f},  // 0 yellow
      {0.0f, 1.0f, 0.0f},  // 1 green
      {0.0f, 1.0f, 1.0f},  // 2 cyan
      {0.0f, 0.0f, 1.0f},  // 3 blue
      {1.0f, 0.0f, 1.0f},  // 4 magenta
      {1.0f, 0.0f, 0.0f},  // 5 red
      {0.0f, 0.5f, 1.0f},  // 6 azure
      {0.5f, 0.0f, 1.0f},  // 7 violet
      {1.0f, 0.0f, 0.5f},  // 8 rose
      {1.0f, 0.5f, 0.0f},  // 9 orange
      {0.5f, 1.0f, 0.0f},  // 10 chartreuse green
      {0.0f, 1.0f, 0.5f},  // 11 spring green
  }};
  return wheel;
}

Rgb paletteColour(int i) {
  const Rgb base = hueWheel()[static_cast<std::size_t>(i % 12)];
  const int ringIndex = (i / 12) % 6;  // six rings: 72 colours before they repeat
  if (ringIndex == 0) return base;
  const float value = 1.0f - 0.14f * static_cast<float>(ringIndex);
  const float white = (ringIndex % 2 == 0) ? 0.25f : 0.0f;  // alternate darker and paler rings
  const auto f = [&](float c) { return std::clamp((c * (1.0f - white) + white) * value, 0.0f, 1.0f); };
  return {f(base.r), f(base.g), f(base.b)};
}

namespace {

float hueDegrees(const Rgb& c) {
  const float mx = std::max({c.r, c.g, c.b}), mn = std::min({c.r, c.g, c.b}), d = mx - mn;
  if (d <= 1e-6f) return -1.0f;  // grey: no hue
  float h;
  if (mx == c.r)
    h = 60.0f * std::fmod((c.g - c.b) / d + 6.0f, 6.0f);
  else if (mx == c.g)
    h = 60.0f * ((c.b - c.r) / d + 2.0f);
  else
    h = 60.0f * ((c.r - c.g) / d + 4.0f);
  return h;
}

bool complementary(const Rgb& a, const Rgb& b) {
  const float ha = hueDegrees(a), hb = hueDegrees(b);
  if (ha < 0 || hb < 0) return true;  // mixing with grey gives grey: treat as forbidden
  float d = std::abs(ha - hb);
  d = std::min(d, 360.0f - d);
  return d > 150.0f;
}

bool close(const Rgb& a, const Rgb& b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b) < 0.05f;
}

struct LabelGraph {
  int n = 0;
  std::vector<std::vector<int>> adj;
};

LabelGraph labelGraph(const MeshGraph& g, const Partition& p, int ring) {
  if (static_cast<int>(p.size()) != g.vertexCount)
    throw InputError("colours", "partition size differs from the vertex count");
  for (int l : p)
    if (l < 0 || static_cast<std::size_t>(l) >= p.size())
      throw InputError("colours", "labels must be dense, in [0, vertex count) (use canonicalize)");
  LabelGraph lg;
  lg.n = labelCount(p);
  lg.adj.resize(static_cast<std::size_t>(lg.n));
  for (const auto& [a, b] : labelAdjacency(g, p)) {
    lg.adj[static_cast<std::size_t>(a)].push_back(b);
    lg.adj[static_cast<std::size_t>(b)].push_back(a);
  }
  if (ring >= 2) {
    std::vector<std::vector<int>> two(lg.adj.size());
    for (std::size_t a = 0; a < lg.adj.size(); ++a) {
      two[a] = lg.adj[a];
      for (int b : lg.adj[a])
        for (int c : lg.adj[static_cast<std::size_t>(b)])
          if (c != static_cast<int>(a)) two[a].push_back(c);
      std::sort(two[a].begin(), two[a].end());
      two[a].erase(std::unique(two[a].begin(), two[a].end()), two[a].end());
    }
    lg.adj = std::move(two);
  }
  return lg;
}

// BFS order over the label graph from `root`, then from every unvisited label (components).
template <class Visit>
void bfs(const LabelGraph& lg, int root, Visit&& visit) {
  std::vector<char> seen(static_cast<std::size_t>(lg.n), 0);
  std::deque<int> q;
  for (int start = -1; start < lg.n; ++start) {
    const int s = start < 0 ? root : start;
    if (s < 0 || seen[static_cast<std::size_t>(s)]) continue;
    seen[static_cast<std::size_t>(s)] = 1;
    q.push_back(s);
    while (!q.empty()) {
      const int a = q.front();
      q.pop_front();
      visit(a);
      for (int b : lg.adj[static_cast<std::size_t>(a)])
        if (!seen[static_cast<std::size_t>(b)]) {
          seen[static_cast<std::size_t>(b)] = 1;
          q.push_back(b);
        }
    }
  }
}

// Next palette index from `cursor` on whose colour no coloured neighbour of `a` has.
int nextFree(const LabelGraph& lg, const SegmentColours& c, const std::vector<char>& done, int a, int& cursor) {
  const auto conflicts = [&](const Rgb& col) {
    for (int b : lg.adj[static_cast<std::size_t>(a)])
      if (done[static_cast<std::size_t>(b)] && close(c.colour[static_cast<std::size_t>(b)], col)) return true;
    return false;
  };
  // 12 wheel colours first (cyclic from the cursor), then the outer rings: a free one exists
  // among the first degree + 1 of those, so the loop is bounded.
  const int limit = 12 + static_cast<int>(lg.adj[static_cast<std::size_t>(a)].size()) + 1 + 72;
  for (int k = 0; k < limit; ++k) {
    const int idx = k < 12 ? (cursor + k) % 12 : k;
    if (!conflicts(paletteColour(idx))) {
      if (k < 12) cursor = (idx + 1) % 12;
      return idx;
    }
  }
  return limit;
}

}  // namespace

SegmentColours colourFirst(const MeshGraph& g, const Partition& p, int ring) {
  const LabelGraph lg = labelGraph(g, p, ring);
  SegmentColours c;
  c.colour.resize(static_cast<std::size_t>(lg.n));
  c.paletteIndex.assign(static_cast<std::size_t>(lg.n), -1);
  if (lg.n == 0) return c;
  const std::vector<double> area = labelAreas(g, p, lg.n);
  const int root = static_cast<int>(std::max_element(area.begin(), area.end()) - area.begin());
  std::vector<char> done(static_cast<std::size_t>(lg.n), 0);
  int cursor = 0;
  bfs(lg, root, [&](int a) {
    const int idx = nextFree(lg, c, done, a, cursor);
    c.paletteIndex[static_cast<std::size_t>(a)] = idx;
    c.colour[static_cast<std::size_t>(a)] = paletteColour(idx);
    done[static_cast<std::size_t>(a)] = 1;
  });
  return c;
}

SegmentColours propagateColours(const MeshGraph& g, const Partition& past, const SegmentColours& pastColours,
                                const Partition& future) {
  if (static_cast<int>(past.size()) != g.vertexCount || static_cast<int>(future.size()) != g.vertexCount)
    throw InputError("colour propagation", "partition sizes differ from the vertex count");
  for (int l : past)
    if (l < 0 || static_cast<std::size_t>(l) >= past.size())
      throw InputError("colour propagation", "past labels must be dense, in [0, vertex count)");
  const int np = labelCount(past);
  if (static_cast<int>(pastColours.colour.size()) < np)
    throw InputError("colour propagation", "fewer past colours than past labels");
  const LabelGraph lg = labelGraph(g, future, 1);
  const int nf = lg.n;
  // Overlap areas (future, past), linear in V.
  std::map<std::pair<int, int>, double> overlapMap;
  for (int v = 0; v < g.vertexCount; ++v)
    overlapMap[{future[static_cast<std::size_t>(v)], past[static_cast<std::size_t>(v)]}] += g.vertexArea[v];
  std::vector<std::vector<std::pair<double, int>>> covers(static_cast<std::size_t>(nf));   // per future: (area, past)
  std::vector<std::pair<double, int>> maxCover(static_cast<std::size_t>(np), {-1.0, -1});  // per past: (area, future)
  for (const auto& [fp, a] : overlapMap) {
    covers[static_cast<std::size_t>(fp.first)].emplace_back(a, fp.second);
    auto& m = maxCover[static_cast<std::size_t>(fp.second)];
    if (a > m.first || (a == m.first && fp.first < m.second)) m = {a, fp.first};
  }
  int root = 0;
  double rootArea = -1.0;
  for (int f = 0; f < nf; ++f) {
    auto& cv = covers[static_cast<std::size_t>(f)];
    std::sort(cv.begin(), cv.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first > y.first : x.second < y.second;
    });
    if (!cv.empty() && cv.front().first > rootArea) rootArea = cv.front().first, root = f;
  }
  SegmentColours c;
  c.colour.resize(static_cast<std::size_t>(nf));
  c.paletteIndex.assign(static_cast<std::size_t>(nf), -1);
  std::vector<char> done(static_cast<std::size_t>(nf), 0);
  std::vector<char> taken(static_cast<std::size_t>(np), 0);  // past colour already inherited
  int cursor = 0;
  for (int idx : pastColours.paletteIndex)
    if (idx >= 0 && idx < 12) cursor = std::max(cursor, (idx + 1) % 12);
  const auto conflicts = [&](int f, const Rgb& col) {
    for (int b : lg.adj[static_cast<std::size_t>(f)])
      if (done[static_cast<std::size_t>(b)] && close(c.colour[static_cast<std::size_t>(b)], col)) return true;
    return false;
  };
  bfs(lg, root, [&](int f) {
    const auto& cv = covers[static_cast<std::size_t>(f)];
    bool set = false;
    for (const auto& [a, pc] : cv) {
      if (taken[static_cast<std::size_t>(pc)] || maxCover[static_cast<std::size_t>(pc)].second != f) continue;
      const Rgb col = pastColours.colour[static_cast<std::size_t>(pc)];
      if (conflicts(f, col)) continue;
      c.colour[static_cast<std::size_t>(f)] = col;
      c.paletteIndex[static_cast<std::size_t>(f)] = pc < static_cast<int>(pastColours.paletteIndex.size())
                                                        ? pastColours.paletteIndex[static_cast<std::size_t>(pc)]
                                                        : -1;
      taken[static_cast<std::size_t>(pc)] = 1;
      set = true;
      break;
    }
    if (!set && cv.size() >= 2) {
      const Rgb a = pastColours.colour[static_cast<std::size_t>(cv[0].second)];
      const Rgb b = pastColours.colour[static_cast<std::size_t>(cv[1].second)];
      const Rgb mix{0.5f * (a.r + b.r), 0.5f * (a.g + b.g), 0.5f * (a.b + b.b)};
      // A mix of mixes drifts to grey over the frames: keep only saturated mixes.
      const float mx = std::max({mix.r, mix.g, mix.b}), mn = std::min({mix.r, mix.g, mix.b});
      const bool saturated = mx > 0 && (mx - mn) / mx >= 0.6f;
      if (!complementary(a, b) && !close(a, b) && saturated && !conflicts(f, mix)) {
        c.colour[static_cast<std::size_t>(f)] = mix;
        c.paletteIndex[static_cast<std::size_t>(f)] = -1;
        set = true;
      }
    }
    if (!set) {
      const int idx = nextFree(lg, c, done, f, cursor);
      c.colour[static_cast<std::size_t>(f)] = paletteColour(idx);
      c.paletteIndex[static_cast<std::size_t>(f)] = idx;
    }
    done[static_cast<std::size_t>(f)] = 1;
  });
  return c;
}

std::vector<SegmentColours> colourSequence(const MeshGraph& g, const std::vector<Partition>& seq) {
  std::vector<SegmentColours> out;
  out.reserve(seq.size());
  for (std::size_t i = 0; i < seq.size(); ++i)
    out.push_back(i == 0 ? colourFirst(g, seq[0]) : propagateColours(g, seq[i - 1], out.back(), seq[i]));
  return out;
}

bool coloursConflictFree(const MeshGraph& g, const Partition& p, const SegmentColours& c) {
  for (const auto& [a, b] : labelAdjacency(g, p))
    if (close(c.colour[static_cast<std::size_t>(a)], c.colour[static_cast<std::size_t>(b)])) return false;
  return true;
}

}  // namespace strata::anim
