#include "anim/deform_tool.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <queue>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace strata::anim {

using json = nlohmann::json;

namespace {

// JSON has no NaN: accept the strings "nan" / "inf" as numbers only to refuse them by name.
double numberOf(const json& j, const std::string& source, const std::string& what) {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    throw InputError(source, what + ": not a finite number ('" + s + "')");
  }
  if (!j.is_number()) throw InputError(source, what + ": expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(source, what + ": not a finite number");
  return v;
}

Eigen::Vector3d vecOf(const json& j, const std::string& source, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw InputError(source, what + ": expected [x, y, z]");
  Eigen::Vector3d v;
  for (size_t i = 0; i < 3; ++i) v[static_cast<int>(i)] = numberOf(j[i], source, what);
  return v;
}

std::vector<std::vector<uint32_t>> neighbours(size_t vertices, const std::vector<uint32_t>& indices) {
  std::vector<std::set<uint32_t>> n(vertices);
  for (size_t t = 0; t + 2 < indices.size(); t += 3)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = indices[t + c], b = indices[t + (c + 1) % 3];
      n[a].insert(b);
      n[b].insert(a);
    }
  std::vector<std::vector<uint32_t>> out(vertices);
  for (size_t v = 0; v < vertices; ++v) out[v].assign(n[v].begin(), n[v].end());
  return out;
}

}  // namespace

StrokeScript parseStrokeScript(const std::string& text, const std::string& source, const Mesh& mesh) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(source, std::string("malformed JSON (") + e.what() + ")");
  }
  if (!j.is_object()) throw InputError(source, "expected an object with \"strokes\"");
  if (!j.contains("strokes") || !j["strokes"].is_array() || j["strokes"].empty())
    throw InputError(source, "\"strokes\": expected a non-empty array");
  StrokeScript s;
  s.source = source;
  const int vertices = static_cast<int>(mesh.positions.size());
  int lastFrame = 0;
  for (size_t i = 0; i < j["strokes"].size(); ++i) {
    const json& js = j["strokes"][i];
    const std::string at = "strokes[" + std::to_string(i) + "]";
    if (!js.is_object()) throw InputError(source, at + ": expected an object");
    Stroke st;
    if (js.contains("vertex")) {
      const double v = numberOf(js["vertex"], source, at + ".vertex");
      if (v != std::floor(v) || v < 0 || v >= vertices)
        throw InputError(source, at + ".vertex: " + js["vertex"].dump() + " is not a vertex of the mesh (0.." +
                                     std::to_string(vertices - 1) + ")");
      st.vertex = static_cast<int>(v);
    } else if (js.contains("point")) {
      const Eigen::Vector3d p = vecOf(js["point"], source, at + ".point");
      double best = std::numeric_limits<double>::infinity();
      for (int v = 0; v < vertices; ++v) {
        const glm::vec3& q = mesh.positions[static_cast<size_t>(v)];
        const double d = (Eigen::Vector3d(q.x, q.y, q.z) - p).squaredNorm();
        if (d < best) {
          best = d;
          st.vertex = v;
        }
      }
    } else {
      throw InputError(source, at + ": needs \"vertex\" or \"point\"");
    }
    if (!js.contains("displacement")) throw InputError(source, at + ": needs \"displacement\"");
    st.displacement = vecOf(js["displacement"], source, at + ".displacement");
    if (!js.contains("radius")) throw InputError(source, at + ": needs \"radius\"");
    st.radius = numberOf(js["radius"], source, at + ".radius");
    if (!(st.radius > 0)) throw InputError(source, at + ".radius: must be > 0");
    if (!js.contains("frames") || !js["frames"].is_array() || js["frames"].size() != 2)
      throw InputError(source, at + ".frames: expected [first, last]");
    const double f0 = numberOf(js["frames"][0], source, at + ".frames"),
                 f1 = numberOf(js["frames"][1], source, at + ".frames");
    if (f0 != std::floor(f0) || f1 != std::floor(f1) || f0 < 1 || f1 < f0 || f1 > 100000)
      throw InputError(source, at + ".frames: need integers 1 <= first <= last (frame 0 is the mesh)");
    st.firstFrame = static_cast<int>(f0);
    st.lastFrame = static_cast<int>(f1);
    if (js.contains("smooth")) {
      const double k = numberOf(js["smooth"], source, at + ".smooth");
      if (k != std::floor(k) || k < 0 || k > 64) throw InputError(source, at + ".smooth: an integer in 0..64");
      st.smooth = static_cast<int>(k);
    }
    lastFrame = std::max(lastFrame, st.lastFrame);
    s.strokes.push_back(st);
  }
  s.frames = lastFrame + 1;
  if (j.contains("frames")) {
    const double f = numberOf(j["frames"], source, "frames");
    if (f != std::floor(f) || f < lastFrame + 1 || f > 100001)
      throw InputError(
          source, "frames: must be an integer >= " + std::to_string(lastFrame + 1) + " (the last stroke's end + 1)");
    s.frames = static_cast<int>(f);
  }
  std::set<int> refs{0};
  if (j.contains("reference")) {
    if (!j["reference"].is_array()) throw InputError(source, "reference: expected an array of frames");
    for (const json& r : j["reference"]) {
      const double f = numberOf(r, source, "reference");
      if (f != std::floor(f) || f < 0 || f >= s.frames)
        throw InputError(source, "reference: frame " + r.dump() + " is not in 0.." + std::to_string(s.frames - 1));
      refs.insert(static_cast<int>(f));
    }
  } else {
    // Each stroke starts a sequence: the frame before its first is the reference frame.
    for (const Stroke& st : s.strokes) refs.insert(st.firstFrame - 1);
  }
  s.referenceFrames.assign(refs.begin(), refs.end());
  return s;
}

StrokeScript loadStrokeScript(const std::string& path, const Mesh& mesh) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open stroke script");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseStrokeScript(ss.str(), path, mesh);
}

std::vector<double> geodesicDistances(const Mesh& mesh, int source) {
  const size_t n = mesh.positions.size();
  const auto adj = neighbours(n, mesh.indices);
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[static_cast<size_t>(source)] = 0.0;
  q.push({0.0, static_cast<uint32_t>(source)});
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (uint32_t u : adj[v]) {
      const glm::vec3 e = mesh.positions[u] - mesh.positions[v];
      const double du = dv + std::sqrt(double(e.x) * e.x + double(e.y) * e.y + double(e.z) * e.z);
      if (du < d[u]) {
        d[u] = du;
        q.push({du, u});
      }
    }
  }
  return d;
}

double warpFalloff(double g, double r) {
  if (!(g < r)) return 0.0;
  const double x = g / r;
  return (1.0 - x * x) * (1.0 - x * x);
}

std::vector<StrokeField> strokeFields(const Mesh& mesh, const StrokeScript& script) {
  Mesh m = mesh;
  if (m.normals.size() != m.positions.size()) computeNormals(m);
  std::vector<StrokeField> out;
  for (const Stroke& s : script.strokes) {
    const std::vector<double> g = geodesicDistances(m, s.vertex);
    const glm::vec3 ns = m.normals[static_cast<size_t>(s.vertex)];
    StrokeField f;
    f.distance.resize(g.size());
    f.weight.resize(g.size());
    for (size_t v = 0; v < g.size(); ++v) {
      f.distance[v] = std::isfinite(g[v]) ? static_cast<float>(g[v]) : std::numeric_limits<float>::max();
      const double angle = 0.5 * (1.0 + double(glm::dot(m.normals[v], ns)));
      f.weight[v] = static_cast<float>(warpFalloff(g[v], s.radius) * std::clamp(angle, 0.0, 1.0));
    }
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<std::vector<float>> evaluateStrokes(const Mesh& mesh, const StrokeScript& script,
                                                const std::vector<StrokeField>& fields) {
  const size_t n = mesh.positions.size();
  const auto adj = neighbours(n, mesh.indices);
  std::vector<float> p(3 * n);
  for (size_t v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) p[3 * v + k] = mesh.positions[v][k];
  std::vector<std::vector<float>> frames{p};
  for (int t = 1; t < script.frames; ++t) {
    int iterations = 0;
    std::vector<bool> region(n, false);
    for (size_t s = 0; s < script.strokes.size(); ++s) {
      const Stroke& st = script.strokes[s];
      if (t < st.firstFrame || t > st.lastFrame) continue;
      const float steps = static_cast<float>(st.lastFrame - st.firstFrame + 1);
      const float delta[3] = {static_cast<float>(st.displacement.x()) / steps,
                              static_cast<float>(st.displacement.y()) / steps,
                              static_cast<float>(st.displacement.z()) / steps};
      for (size_t v = 0; v < n; ++v) {
        const float w = fields[s].weight[v];
        if (w != 0.0f)
          for (int k = 0; k < 3; ++k) p[3 * v + k] = p[3 * v + k] + w * delta[k];
        if (fields[s].distance[v] < static_cast<float>(st.radius) && st.smooth > 0) region[v] = true;
      }
      iterations = std::max(iterations, st.smooth);
    }
    // Jacobi iterations of the umbrella operator, lambda = 1/2, inside the region only.
    for (int it = 0; it < iterations; ++it) {
      std::vector<float> q = p;
      for (size_t v = 0; v < n; ++v) {
        if (!region[v] || adj[v].empty()) continue;
        for (int k = 0; k < 3; ++k) {
          float sum = 0.0f;
          for (uint32_t u : adj[v]) sum += p[3 * u + k];
          const float mean = sum / static_cast<float>(adj[v].size());
          q[3 * v + k] = p[3 * v + k] + 0.5f * (mean - p[3 * v + k]);
        }
      }
      p.swap(q);
    }
    frames.push_back(p);
  }
  return frames;
}

std::vector<float> weightedNormals(const std::vector<float>& p, const std::vector<uint32_t>& indices) {
  const size_t n = p.size() / 3;
  std::vector<float> out(3 * n, 0.0f);
  auto at = [&](uint32_t v) { return glm::vec3(p[3 * v], p[3 * v + 1], p[3 * v + 2]); };
  std::vector<glm::vec3> acc(n, glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t i[3] = {indices[t], indices[t + 1], indices[t + 2]};
    const glm::vec3 a = at(i[0]), b = at(i[1]), c = at(i[2]);
    const glm::vec3 cr = glm::cross(b - a, c - a);  // |cr| = 2 area
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 e1 = at(i[(k + 1) % 3]) - at(i[k]), e2 = at(i[(k + 2) % 3]) - at(i[k]);
      const float l = glm::length(e1) * glm::length(e2);
      const float angle = l > 0.0f ? std::acos(std::clamp(glm::dot(e1, e2) / l, -1.0f, 1.0f)) : 0.0f;
      acc[i[k]] += angle * cr;  // area (|cr| / 2, the 1/2 cancels) times the corner angle
    }
  }
  for (size_t v = 0; v < n; ++v) {
    const float l = glm::length(acc[v]);
    const glm::vec3 nv = l > 0.0f ? acc[v] / l : glm::vec3(0.0f, 0.0f, 1.0f);
    for (int k = 0; k < 3; ++k) out[3 * v + k] = nv[k];
  }
  return out;
}

MeshAnimation strokeAnimation(const Mesh& mesh, const std::vector<std::vector<float>>& frames,
                              const std::string& name) {
  MeshAnimation a;
  a.name = name;
  const int n = static_cast<int>(mesh.positions.size());
  auto toMatrix = [&](const std::vector<float>& p) {
    Eigen::Matrix3Xd m(3, n);
    for (int v = 0; v < n; ++v)
      for (int k = 0; k < 3; ++k) m(k, v) = p[3 * static_cast<size_t>(v) + k];
    return m;
  };
  a.rest = toMatrix(frames.at(0));
  for (size_t f = 1; f < frames.size(); ++f) a.poses.push_back(toMatrix(frames[f]));
  a.faces.resize(3, static_cast<Eigen::Index>(mesh.triangleCount()));
  for (size_t t = 0; t < mesh.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) a.faces(k, static_cast<Eigen::Index>(t)) = static_cast<int>(mesh.indices[3 * t + k]);
  return a;
}

void requireSameConnectivity(const Mesh& reference, const Mesh& frame, const std::string& source) {
  if (reference.positions.size() != frame.positions.size())
    throw InputError(source, "the reference frame has " + std::to_string(reference.positions.size()) +
                                 " vertices, the frame " + std::to_string(frame.positions.size()) +
                                 " (dynamic rules need one connectivity)");
  if (reference.indices != frame.indices)
    throw InputError(source,
                     "the reference frame's triangles differ from the frame's (dynamic rules need one connectivity)");
}

void writeObjSequence(const MeshAnimation& anim, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  auto write = [&](const Eigen::Matrix3Xd& p, const std::string& path) {
    std::ofstream out(path);
    if (!out) throw InputError(path, "cannot write");
    out.precision(9);
    for (Eigen::Index v = 0; v < p.cols(); ++v) out << "v " << p(0, v) << ' ' << p(1, v) << ' ' << p(2, v) << '\n';
    for (Eigen::Index f = 0; f < anim.faces.cols(); ++f)
      out << "f " << anim.faces(0, f) + 1 << ' ' << anim.faces(1, f) + 1 << ' ' << anim.faces(2, f) + 1 << '\n';
  };
  std::string base = dir;
  while (base.size() > 1 && base.back() == '/') base.pop_back();
  write(anim.rest, base + ".obj");
  for (size_t i = 0; i < anim.poses.size(); ++i)
    write(anim.poses[i], (fs::path(dir) / (std::to_string(i + 1) + ".obj")).string());
}

}  // namespace strata::anim
