#include "scene/js_mesh.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/finite.h"

namespace strata {

Mesh parseJsMesh(const std::string& text, const std::string& src) {
  nlohmann::json positions, cells;
  size_t at = 0;
  while ((at = text.find("exports.", at)) != std::string::npos) {
    const size_t eq = text.find('=', at);
    if (eq == std::string::npos) throw InputError(src, "an 'exports.' without an assignment");
    const std::string name = text.substr(at + 8, eq - at - 8);
    size_t end = text.find("exports.", eq);
    std::string rhs = text.substr(eq + 1, end == std::string::npos ? std::string::npos : end - eq - 1);
    while (!rhs.empty() && (rhs.back() == ';' || std::isspace(static_cast<unsigned char>(rhs.back())))) rhs.pop_back();
    nlohmann::json value = nlohmann::json::parse(rhs, nullptr, false);
    if (value.is_discarded())
      throw InputError(src, "exports." + name + " is not a JSON array (truncated or malformed)");
    if (name == "positions")
      positions = std::move(value);
    else if (name == "cells")
      cells = std::move(value);
    at = eq;
  }
  if (!positions.is_array() || positions.empty()) throw InputError(src, "no exports.positions array");
  if (!cells.is_array() || cells.empty()) throw InputError(src, "no exports.cells array");
  Mesh m;
  m.name = src;
  for (size_t i = 0; i < positions.size(); ++i) {
    const auto& p = positions[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw InputError(src, "positions[" + std::to_string(i) + "] is not three numbers");
    for (int k = 0; k < 3; ++k)  // checked as double before the cast (issue 18)
      if (!fitsFloat(p[k].get<double>()))
        throw InputError(src, "positions[" + std::to_string(i) + "] is out of the 32-bit float range");
    m.positions.emplace_back(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    if (!c.is_array() || c.size() < 3)
      throw InputError(src, "cells[" + std::to_string(i) + "] has fewer than 3 indices");
    std::vector<uint32_t> poly;
    for (const auto& v : c) {
      if (!v.is_number_integer() || v.get<long long>() < 0 ||
          v.get<long long>() >= static_cast<long long>(m.positions.size()))
        throw InputError(src, "cells[" + std::to_string(i) + "] has an index out of range");
      poly.push_back(v.get<uint32_t>());
    }
    for (size_t k = 1; k + 1 < poly.size(); ++k) m.indices.insert(m.indices.end(), {poly[0], poly[k], poly[k + 1]});
  }
  validateMesh(m, src);
  return m;
}

Mesh loadJsMesh(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot open file (the npm package is installed by tools/setup/deps.sh)");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parseJsMesh(ss.str(), path);
}

}  // namespace strata
