#include "anim/mesh_animation.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "scene/obj.h"

namespace strata::anim {
namespace fs = std::filesystem;

Mesh toMesh(const Eigen::Matrix3Xd& positions, const Eigen::Matrix3Xi& faces, const std::string& name) {
  Mesh m;
  m.name = name;
  m.positions.reserve(static_cast<size_t>(positions.cols()));
  for (Eigen::Index v = 0; v < positions.cols(); ++v)
    m.positions.emplace_back(static_cast<float>(positions(0, v)), static_cast<float>(positions(1, v)),
                             static_cast<float>(positions(2, v)));
  m.indices.reserve(static_cast<size_t>(faces.cols()) * 3);
  for (Eigen::Index f = 0; f < faces.cols(); ++f)
    for (int k = 0; k < 3; ++k) m.indices.push_back(static_cast<uint32_t>(faces(k, f)));
  computeNormals(m);
  return m;
}

void validateAnimation(const MeshAnimation& anim, const std::string& source) {
  if (anim.rest.cols() == 0) throw InputError(source, "animation has no vertices");
  if (anim.faces.cols() == 0) throw InputError(source, "animation has no faces");
  if (anim.poses.empty()) throw InputError(source, "animation has no poses (empty sequence)");
  if (!anim.rest.allFinite()) throw InputError(source, "rest pose has a non-finite coordinate");
  for (std::size_t p = 0; p < anim.poses.size(); ++p) {
    if (anim.poses[p].cols() != anim.rest.cols())
      throw InputError(source, "pose " + std::to_string(p) + " has " + std::to_string(anim.poses[p].cols()) +
                                   " vertices, the rest pose " + std::to_string(anim.rest.cols()));
    if (!anim.poses[p].allFinite())
      throw InputError(source, "pose " + std::to_string(p) + " has a non-finite coordinate");
  }
  if (anim.faces.minCoeff() < 0 || anim.faces.maxCoeff() >= anim.rest.cols())
    throw InputError(source, "a face index is out of range");
  const auto far = [&](const Eigen::Matrix3Xd& x, const std::string& which) {
    const int v = findOutlier(x);
    if (v >= 0)
      throw InputError(source, which + " vertex " + std::to_string(v) + " (" + std::to_string(x(0, v)) + ", " +
                                   std::to_string(x(1, v)) + ", " + std::to_string(x(2, v)) +
                                   ") lies absurdly far from the rest of the mesh");
  };
  far(anim.rest, "rest pose");
  for (std::size_t p = 0; p < anim.poses.size(); ++p) far(anim.poses[p], "pose " + std::to_string(p));
}

int findOutlier(const Eigen::Matrix3Xd& x) {
  const Eigen::Index V = x.cols();
  if (V == 0) return -1;
  for (Eigen::Index v = 0; v < V; ++v)
    if (x.col(v).cwiseAbs().maxCoeff() > kMaxCoordinate) return static_cast<int>(v);
  if (V < 4) return -1;
  // Robust centre and spread: the per-axis median and the median distance to it. One wild
  // vertex moves neither, so it stands out by kOutlierRatio.
  Eigen::Vector3d centre;
  std::vector<double> c(static_cast<std::size_t>(V));
  for (int a = 0; a < 3; ++a) {
    for (Eigen::Index v = 0; v < V; ++v) c[static_cast<std::size_t>(v)] = x(a, v);
    std::nth_element(c.begin(), c.begin() + V / 2, c.end());
    centre[a] = c[static_cast<std::size_t>(V / 2)];
  }
  std::vector<double> d(static_cast<std::size_t>(V));
  for (Eigen::Index v = 0; v < V; ++v) d[static_cast<std::size_t>(v)] = (x.col(v) - centre).norm();
  std::vector<double> sorted = d;
  std::nth_element(sorted.begin(), sorted.begin() + V / 2, sorted.end());
  const double spread = sorted[static_cast<std::size_t>(V / 2)];
  if (!(spread > 0)) return -1;  // half the vertices at one point: no scale to judge by
  for (Eigen::Index v = 0; v < V; ++v)
    if (d[static_cast<std::size_t>(v)] > kOutlierRatio * spread) return static_cast<int>(v);
  return -1;
}

std::size_t objVertexLine(const std::string& path, int vertex) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  std::size_t no = 0;
  int seen = 0;
  while (std::getline(f, line)) {
    ++no;
    const std::size_t b = line.find_first_not_of(" \t");
    if (b != std::string::npos && line.compare(b, 2, "v ") == 0 && seen++ == vertex) return no;
    if (b != std::string::npos && line.compare(b, 2, "v\t") == 0 && seen++ == vertex) return no;
  }
  return 0;
}

namespace {

// Splits "mesh_0012.obj" into ("mesh_", 12); names without a number get -1.
std::pair<std::string, long long> splitNumber(const std::string& stem) {
  std::size_t e = stem.size();
  while (e > 0 && !std::isdigit(static_cast<unsigned char>(stem[e - 1]))) --e;
  std::size_t b = e;
  while (b > 0 && std::isdigit(static_cast<unsigned char>(stem[b - 1]))) --b;
  if (b == e) return {stem, -1};
  return {stem.substr(0, b), std::stoll(stem.substr(b, std::min<std::size_t>(e - b, 18)))};
}

Eigen::Matrix3Xd toMatrix(const Mesh& m) {
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(m.positions.size()));
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    out.col(static_cast<Eigen::Index>(i)) = Eigen::Vector3d(m.positions[i].x, m.positions[i].y, m.positions[i].z);
  return out;
}

}  // namespace

std::vector<std::string> listObjFrames(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "not a folder of OBJ frames");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) {
      std::string ext = e.path().extension().string();
      for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (ext == ".obj") files.push_back(e.path());  // 7.OBJ too
    }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    auto sa = splitNumber(a.stem().string()), sb = splitNumber(b.stem().string());
    return sa != sb ? sa < sb : a < b;
  });
  std::vector<std::string> out;
  for (const auto& f : files) out.push_back(f.string());
  return out;
}

MeshAnimation loadObjSequence(const std::string& dirIn) {
  fs::path dir = fs::path(dirIn).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();
  const std::vector<std::string> frames = listObjFrames(dir.string());
  if (frames.empty()) throw InputError(dir.string(), "no .obj frames in the folder (empty sequence)");

  MeshAnimation anim;
  anim.name = dir.filename().string();
  const fs::path restPath = dir.parent_path() / (dir.filename().string() + ".obj");
  std::error_code ec;
  const std::string restFile = fs::exists(restPath, ec) ? restPath.string() : frames.front();
  const Mesh rest = loadObj(restFile);
  anim.rest = toMatrix(rest);
  // A wild vertex is named by file and line (validateAnimation below names it by pose).
  const auto checkFar = [](const Eigen::Matrix3Xd& x, const std::string& file) {
    const int v = findOutlier(x);
    if (v < 0) return;
    throw InputError(file + ":" + std::to_string(objVertexLine(file, v)),
                     "vertex " + std::to_string(v + 1) + " (" + std::to_string(x(0, v)) + ", " +
                         std::to_string(x(1, v)) + ", " + std::to_string(x(2, v)) +
                         ") lies absurdly far from the rest of the mesh (a typo or a corrupt frame?)");
  };
  checkFar(anim.rest, restFile);
  anim.faces.resize(3, static_cast<Eigen::Index>(rest.triangleCount()));
  for (std::size_t t = 0; t < rest.triangleCount(); ++t)
    for (int c = 0; c < 3; ++c) anim.faces(c, static_cast<Eigen::Index>(t)) = static_cast<int>(rest.indices[3 * t + c]);

  anim.poses.reserve(frames.size());
  for (const std::string& f : frames) {
    const Mesh m = loadObj(f);
    if (m.positions.size() != rest.positions.size())
      throw InputError(f, "frame has " + std::to_string(m.positions.size()) + " vertices, the rest pose " +
                              std::to_string(rest.positions.size()));
    if (m.indices != rest.indices)
      throw InputError(f, "frame's faces differ from the rest pose's (connectivity must be fixed)");
    anim.poses.push_back(toMatrix(m));
    checkFar(anim.poses.back(), f);
  }
  validateAnimation(anim, dir.string());
  return anim;
}

}  // namespace strata::anim
