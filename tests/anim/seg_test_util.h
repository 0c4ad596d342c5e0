// Helpers shared by the segmentation tests.
#pragma once

#include <algorithm>
#include <map>
#include <random>
#include <vector>

#include "anim/mesh_graph.h"

namespace strata::anim::test {

/// Fraction of vertices whose segment's majority ground-truth id is their own.
inline double purity(const Partition& seg, const std::vector<int>& truth) {
  std::map<std::pair<int, int>, int> n;
  for (std::size_t v = 0; v < seg.size(); ++v) ++n[{seg[v], truth[v]}];
  std::map<int, int> best;
  for (const auto& [k, c] : n) best[k.first] = std::max(best[k.first], c);
  int good = 0;
  for (const auto& [s, c] : best) good += c;
  return static_cast<double>(good) / static_cast<double>(seg.size());
}

/// True when every label of `fine` lies inside one label of `coarse`.
inline bool refines(const Partition& fine, const Partition& coarse) {
  std::map<int, int> m;
  for (std::size_t v = 0; v < fine.size(); ++v) {
    auto [it, fresh] = m.emplace(fine[v], coarse[v]);
    if (!fresh && it->second != coarse[v]) return false;
  }
  return true;
}

/// A random relabelling of a partition (same sets, other ids).
inline Partition relabel(const Partition& p, std::mt19937& rng) {
  std::vector<int> perm(static_cast<std::size_t>(labelCount(p)));
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<int>(i);
  std::shuffle(perm.begin(), perm.end(), rng);
  Partition out(p.size());
  for (std::size_t v = 0; v < p.size(); ++v) out[v] = perm[static_cast<std::size_t>(p[v])];
  return out;
}

}  // namespace strata::anim::test
