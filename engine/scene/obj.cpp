#include "scene/obj.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/error.h"

namespace strata {
namespace {

std::string_view nextToken(std::string_view& line) {
  std::size_t b = line.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) {
    line = {};
    return {};
  }
  std::size_t e = line.find_first_of(" \t\r", b);
  if (e == std::string_view::npos) e = line.size();
  std::string_view tok = line.substr(b, e - b);
  line.remove_prefix(e);
  return tok;
}

float parseFloat(std::string_view tok, const std::string& where) {
  float v = 0.0f;
  auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec == std::errc::result_out_of_range && ptr == tok.data() + tok.size()) {
    // A well-formed number that a float cannot hold: too large (1e39) or too small (1e-50).
    double d = 0.0;
    std::from_chars(tok.data(), tok.data() + tok.size(), d);
    if (std::abs(d) >= 1.0)
      throw InputError(where, "coordinate '" + std::string(tok) + "' is out of the 32-bit float range (|x| > 3.4e38)");
    return 0.0f;  // underflow: the nearest float is zero
  }
  if (ec != std::errc() || ptr != tok.data() + tok.size())
    throw InputError(where, "malformed number '" + std::string(tok) + "'");
  if (!std::isfinite(v)) throw InputError(where, "non-finite coordinate '" + std::string(tok) + "'");
  return v;
}

}  // namespace

Mesh parseObj(const std::string& text, const std::string& source) {
  Mesh mesh;
  std::istringstream in(text);
  std::string raw;
  std::size_t lineNo = 0;
  std::vector<uint32_t> poly;
  while (std::getline(in, raw)) {
    ++lineNo;
    std::string_view line(raw);
    std::string_view key = nextToken(line);
    if (key.empty() || key[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(lineNo);
    if (key == "v") {
      glm::vec3 p;
      for (int i = 0; i < 3; ++i) {
        std::string_view tok = nextToken(line);
        if (tok.empty()) throw InputError(where, "vertex record with fewer than 3 coordinates");
        p[i] = parseFloat(tok, where);
      }
      mesh.positions.push_back(p);
    } else if (key == "f") {
      poly.clear();
      for (std::string_view tok = nextToken(line); !tok.empty(); tok = nextToken(line)) {
        std::string_view idx = tok.substr(0, tok.find('/'));
        long long v = 0;
        auto [ptr, ec] = std::from_chars(idx.data(), idx.data() + idx.size(), v);
        if (ec != std::errc() || ptr != idx.data() + idx.size() || v == 0)
          throw InputError(where, "malformed face index '" + std::string(tok) + "'");
        const long long n = static_cast<long long>(mesh.positions.size());
        const long long resolved = v > 0 ? v - 1 : n + v;  // negative: relative to the end
        if (resolved < 0 || resolved >= n)
          throw InputError(
              where, "face index " + std::to_string(v) + " out of range (" + std::to_string(n) + " vertices so far)");
        poly.push_back(static_cast<uint32_t>(resolved));
      }
      if (poly.size() < 3) throw InputError(where, "face with fewer than 3 vertices");
      for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
        mesh.indices.push_back(poly[0]);
        mesh.indices.push_back(poly[i]);
        mesh.indices.push_back(poly[i + 1]);
      }
    }
    // vn, vt, o, g, s, usemtl, mtllib...: not needed by the engine.
  }
  if (mesh.positions.empty()) throw InputError(source, "no vertices (empty or truncated OBJ file)");
  if (mesh.indices.empty()) throw InputError(source, "no faces (empty or truncated OBJ file)");
  validateMesh(mesh, source);
  return mesh;
}

Mesh loadObj(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not an OBJ file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot open file");
  std::ostringstream ss;
  ss << f.rdbuf();
  Mesh m = parseObj(ss.str(), path);
  m.name = path;
  return m;
}

}  // namespace strata
