// The models of the static-vs-dynamic trim table (trim/dyn_table.h) from stroke scripts:
// header-only, since strata_passes does not link strata_anim (the deformation tool's CPU
// evaluation); the callers (vkbench --trim-dynamic, strata-anim render --table) link both.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "anim/deform_tool.h"
#include "core/error.h"
#include "trim/dyn_table.h"

namespace strata::passes {

/// S_r = the script's first frame, S_t = its last (the CPU evaluation of the tool).
inline DynTableModel dynTableModelOf(const std::string& name, const Mesh& mesh, const std::string& strokesPath) {
  const anim::StrokeScript script = anim::loadStrokeScript(strokesPath, mesh);
  const std::vector<std::vector<float>> frames = anim::evaluateStrokes(mesh, script, anim::strokeFields(mesh, script));
  auto meshAt = [&](const std::vector<float>& p) {
    Mesh m = mesh;
    for (size_t v = 0; v < m.positions.size(); ++v) m.positions[v] = {p[3 * v], p[3 * v + 1], p[3 * v + 2]};
    computeNormals(m);
    return m;
  };
  return {name, meshAt(frames.front()), meshAt(frames.back())};
}

/// `spec`: MESH@STROKES[;MESH@STROKES...] (MESH as loadDynMesh takes it), or "table": the
/// deformed sphere (sphere_push.json), the subdivided torus at levels 1, 2, 3
/// (torus_push.json) and, where `horseObj` exists, the horse (horse_push.json); stroke
/// scripts of "table" from `strokesDir`.
inline std::vector<DynTableModel> dynTableModels(const std::string& spec, const std::string& strokesDir,
                                                 const std::string& horseObj) {
  std::vector<std::pair<std::string, std::string>> items;
  if (spec == "table") {
    const std::string s = strokesDir + "/";
    items = {{"builtin:sphere", s + "sphere_push.json"},
             {"builtin:torus?level=1", s + "torus_push.json"},
             {"builtin:torus?level=2", s + "torus_push.json"},
             {"builtin:torus?level=3", s + "torus_push.json"}};
    if (!horseObj.empty() && std::filesystem::exists(horseObj)) items.push_back({horseObj, s + "horse_push.json"});
  } else {
    size_t from = 0;
    while (from <= spec.size()) {
      const size_t end = std::min(spec.find(';', from), spec.size());
      const std::string item = spec.substr(from, end - from);
      const size_t at = item.find('@');
      if (at == std::string::npos || at == 0 || at + 1 == item.size())
        throw UsageError("--trim-dynamic", "expected table or MESH@STROKES[;MESH@STROKES...], got '" + spec + "'");
      items.push_back({item.substr(0, at), item.substr(at + 1)});
      from = end + 1;
    }
  }
  std::vector<DynTableModel> models;
  for (const auto& [mesh, strokes] : items) {
    const std::string name =
        mesh.rfind("builtin:", 0) == 0 ? mesh.substr(8) : std::filesystem::path(mesh).filename().string();
    models.push_back(dynTableModelOf(name, loadDynMesh(mesh), strokes));
  }
  return models;
}

}  // namespace strata::passes
