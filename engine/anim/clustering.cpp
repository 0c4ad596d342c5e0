#include "anim/clustering.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numeric>
#include <queue>

#include "anim/parallel.h"
#include "core/error.h"
#include "core/parameter_error.h"

namespace strata::anim {

PartitionMethod parsePartitionMethod(const std::string& name) {
  if (name == "hierarchical") return PartitionMethod::Hierarchical;
  if (name == "growing") return PartitionMethod::RegionGrowing;
  throw ParameterError("partitioning", "unknown partitioning '" + name + "' (hierarchical, growing)");
}

const char* partitionMethodName(PartitionMethod m) {
  return m == PartitionMethod::Hierarchical ? "hierarchical" : "growing";
}

namespace {

void checkFeature(const MeshGraph& g, const Eigen::VectorXd& f, int clusters) {
  if (f.size() != g.vertexCount) throw InputError("partitioning", "feature size differs from the vertex count");
  if (!f.allFinite()) throw InputError("partitioning", "feature has a non-finite value");
  if (clusters < 1) throw InputError("partitioning", "the number of clusters must be at least 1");
}

struct QItem {
  double cost;
  int vertex;
  int region;
  bool operator>(const QItem& o) const {
    if (cost != o.cost) return cost > o.cost;
    if (vertex != o.vertex) return vertex > o.vertex;
    return region > o.region;
  }
};

}  // namespace

Partition seededRegionGrowing(const MeshGraph& g, const Eigen::VectorXd& feature, const std::vector<int>& seeds,
                              const std::vector<double>& regionValue, const std::vector<char>& mask) {
  if (seeds.size() != regionValue.size()) throw InputError("region growing", "one value per seed is needed");
  const auto inMask = [&](int v) { return mask.empty() || mask[static_cast<std::size_t>(v)] != 0; };
  Partition label(static_cast<std::size_t>(g.vertexCount), -1);
  std::priority_queue<QItem, std::vector<QItem>, std::greater<QItem>> q;
  for (std::size_t r = 0; r < seeds.size(); ++r) {
    const int s = seeds[r];
    if (s < 0 || s >= g.vertexCount || !inMask(s))
      throw InputError("region growing", "a seed is outside the mesh or mask");
    q.push({0.0, s, static_cast<int>(r)});
  }
  // Each vertex is pushed at most once per incident edge plus once as a seed: bounded.
  while (!q.empty()) {
    const QItem it = q.top();
    q.pop();
    if (label[static_cast<std::size_t>(it.vertex)] >= 0) continue;
    label[static_cast<std::size_t>(it.vertex)] = it.region;
    const double value = regionValue[static_cast<std::size_t>(it.region)];
    g.forNeighbours(it.vertex, [&](int w) {
      if (label[static_cast<std::size_t>(w)] < 0 && inMask(w)) q.push({std::abs(feature[w] - value), w, it.region});
    });
  }
  return label;
}

Partition hierarchicalClustering(const MeshGraph& g, const Eigen::VectorXd& feature, int clusters) {
  checkFeature(g, feature, clusters);
  // Start from the mesh's connected components (a cluster cannot span two of them).
  const Partition none(static_cast<std::size_t>(g.vertexCount), 0);
  Partition label = equalLabelComponents(g, {&none});
  int count = labelCount(label);

  std::vector<std::vector<int>> members(static_cast<std::size_t>(count));
  for (int v = 0; v < g.vertexCount; ++v)
    members[static_cast<std::size_t>(label[static_cast<std::size_t>(v)])].push_back(v);
  std::vector<char> splittable(members.size(), 1);
  const auto sse = [&](const std::vector<int>& m) {
    double s = 0, s2 = 0;
    for (int v : m) {
      s += feature[v];
      s2 += feature[v] * feature[v];
    }
    return std::max(0.0, s2 - s * s / static_cast<double>(std::max<std::size_t>(m.size(), 1)));
  };
  std::vector<double> clusterSse(members.size());
  for (std::size_t c = 0; c < members.size(); ++c) clusterSse[c] = sse(members[c]);

  std::vector<char> mask(static_cast<std::size_t>(g.vertexCount), 0);
  std::vector<std::pair<double, int>> values;
  // Each iteration either adds a cluster or marks one unsplittable: at most 2 * clusters + components.
  for (int guard = 0; count < clusters && guard < 2 * clusters + count + 1; ++guard) {
    int best = -1;
    for (std::size_t c = 0; c < members.size(); ++c)
      if (splittable[c] && members[c].size() >= 2 &&
          (best < 0 || clusterSse[c] > clusterSse[static_cast<std::size_t>(best)]))
        best = static_cast<int>(c);
    if (best < 0) break;
    std::vector<int>& m = members[static_cast<std::size_t>(best)];
    // Optimal 1D two-means threshold: minimise SSE(low) + SSE(high) over sorted prefixes.
    values.clear();
    for (int v : m) values.emplace_back(feature[v], v);
    std::sort(values.begin(), values.end());
    const double range = values.back().first - values.front().first;
    if (!(range > 1e-12 * std::max(1.0, std::abs(values.back().first)))) {
      splittable[static_cast<std::size_t>(best)] = 0;
      continue;
    }
    const std::size_t n = values.size();
    std::vector<double> pre(n + 1, 0.0), pre2(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      pre[i + 1] = pre[i] + values[i].first;
      pre2[i + 1] = pre2[i] + values[i].first * values[i].first;
    }
    std::size_t cut = 1;
    double bestCost = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < n; ++i) {
      if (values[i].first == values[i - 1].first) continue;  // cut only between distinct values
      const double sl = pre[i], sr = pre[n] - pre[i];
      const double cost = (pre2[i] - sl * sl / i) + (pre2[n] - pre2[i] - sr * sr / (n - i));
      if (cost < bestCost) {
        bestCost = cost;
        cut = i;
      }
    }
    const double meanLow = pre[cut] / cut, meanHigh = (pre[n] - pre[cut]) / (n - cut);
    int seedLow = values[0].second, seedHigh = values[n - 1].second;
    double dLow = std::numeric_limits<double>::infinity(), dHigh = dLow;
    for (std::size_t i = 0; i < n; ++i) {
      const double d0 = std::abs(values[i].first - meanLow), d1 = std::abs(values[i].first - meanHigh);
      if (i < cut && d0 < dLow) dLow = d0, seedLow = values[i].second;
      if (i >= cut && d1 < dHigh) dHigh = d1, seedHigh = values[i].second;
    }
    for (int v : m) mask[static_cast<std::size_t>(v)] = 1;
    const Partition halves = seededRegionGrowing(g, feature, {seedLow, seedHigh}, {meanLow, meanHigh}, mask);
    for (int v : m) mask[static_cast<std::size_t>(v)] = 0;
    std::vector<int> low, high;
    for (int v : m) (halves[static_cast<std::size_t>(v)] == 0 ? low : high).push_back(v);
    if (low.empty() || high.empty()) {  // cannot happen for a connected cluster; stay safe
      splittable[static_cast<std::size_t>(best)] = 0;
      continue;
    }
    m = std::move(low);
    clusterSse[static_cast<std::size_t>(best)] = sse(m);
    members.push_back(std::move(high));
    clusterSse.push_back(sse(members.back()));
    splittable.push_back(1);
    ++count;
  }
  for (std::size_t c = 0; c < members.size(); ++c)
    for (int v : members[c]) label[static_cast<std::size_t>(v)] = static_cast<int>(c);
  canonicalize(label);
  return label;
}

namespace {
std::vector<int> quantileSeeds(const Eigen::VectorXd& f, int k) {
  std::vector<int> order(static_cast<std::size_t>(f.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
  std::vector<int> seeds;
  for (int i = 0; i < k; ++i) {
    const auto pos = static_cast<std::size_t>((i + 0.5) / k * static_cast<double>(order.size()));
    seeds.push_back(order[std::min(pos, order.size() - 1)]);
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  return seeds;
}
}  // namespace

Partition regionGrowing(const MeshGraph& g, const Eigen::VectorXd& feature, int clusters, int iterations) {
  checkFeature(g, feature, clusters);
  std::vector<int> seeds = quantileSeeds(feature, std::min(clusters, g.vertexCount));
  // One seed for every mesh component that has none.
  const Partition none(static_cast<std::size_t>(g.vertexCount), 0);
  const Partition comp = equalLabelComponents(g, {&none});
  std::vector<char> seeded(static_cast<std::size_t>(labelCount(comp)), 0);
  for (int s : seeds) seeded[static_cast<std::size_t>(comp[static_cast<std::size_t>(s)])] = 1;
  for (int v = 0; v < g.vertexCount; ++v)
    if (!seeded[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])]) {
      seeded[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])] = 1;
      seeds.push_back(v);
    }
  std::vector<double> value;
  for (int s : seeds) value.push_back(feature[s]);
  Partition label = seededRegionGrowing(g, feature, seeds, value);
  for (int it = 1; it < std::max(1, iterations); ++it) {
    // Re-seed at the vertex nearest each region's mean, grow again.
    const std::size_t k = seeds.size();
    std::vector<double> sum(k, 0.0);
    std::vector<int> n(k, 0);
    for (int v = 0; v < g.vertexCount; ++v) {
      sum[static_cast<std::size_t>(label[static_cast<std::size_t>(v)])] += feature[v];
      ++n[static_cast<std::size_t>(label[static_cast<std::size_t>(v)])];
    }
    std::vector<double> best(k, std::numeric_limits<double>::infinity());
    for (std::size_t r = 0; r < k; ++r) value[r] = n[r] > 0 ? sum[r] / n[r] : value[r];
    for (int v = 0; v < g.vertexCount; ++v) {
      const auto r = static_cast<std::size_t>(label[static_cast<std::size_t>(v)]);
      const double d = std::abs(feature[v] - value[r]);
      if (d < best[r]) best[r] = d, seeds[r] = v;
    }
    Partition next = seededRegionGrowing(g, feature, seeds, value);
    if (next == label) break;
    label = std::move(next);
  }
  canonicalize(label);
  return label;
}

Partition kMeans1D(const Eigen::VectorXd& feature, int clusters, int iterations) {
  if (clusters < 1) throw InputError("k-means", "the number of clusters must be at least 1");
  if (!feature.allFinite()) throw InputError("k-means", "feature has a non-finite value");
  const std::vector<int> seeds = quantileSeeds(feature, std::min<int>(clusters, static_cast<int>(feature.size())));
  std::vector<double> centre;
  for (int s : seeds) centre.push_back(feature[s]);
  Partition label(static_cast<std::size_t>(feature.size()), 0);
  for (int it = 0; it < std::max(1, iterations); ++it) {
    for (Eigen::Index v = 0; v < feature.size(); ++v) {
      std::size_t best = 0;
      for (std::size_t c = 1; c < centre.size(); ++c)
        if (std::abs(feature[v] - centre[c]) < std::abs(feature[v] - centre[best])) best = c;
      label[static_cast<std::size_t>(v)] = static_cast<int>(best);
    }
    std::vector<double> sum(centre.size(), 0.0);
    std::vector<int> n(centre.size(), 0);
    for (Eigen::Index v = 0; v < feature.size(); ++v) {
      sum[static_cast<std::size_t>(label[static_cast<std::size_t>(v)])] += feature[v];
      ++n[static_cast<std::size_t>(label[static_cast<std::size_t>(v)])];
    }
    for (std::size_t c = 0; c < centre.size(); ++c)
      if (n[c] > 0) centre[c] = sum[c] / n[c];
  }
  canonicalize(label);
  return label;
}

std::vector<Partition> partitionPoses(const MeshGraph& g, const FeatureSequence& features,
                                      const PosePartitionOptions& o) {
  std::vector<Partition> out(features.size());
  std::atomic<int> done{0};
  std::mutex progressMutex;
  parallelFor(static_cast<int>(features.size()), o.threads, [&](int p) {
    const Eigen::VectorXd& f = features[static_cast<std::size_t>(p)];
    out[static_cast<std::size_t>(p)] = o.method == PartitionMethod::Hierarchical
                                           ? hierarchicalClustering(g, f, o.clusters)
                                           : regionGrowing(g, f, o.clusters, o.iterations);
    const int d = ++done;
    if (o.progress) {
      std::lock_guard<std::mutex> lock(progressMutex);
      o.progress(d, static_cast<int>(features.size()));
    }
  });
  return out;
}

}  // namespace strata::anim
