// Thesis Table 8.3 style comparison of static and dynamic trimming (8.1.2): per model (a
// mesh deformed by a stroke script: its first frame is S_r, its last S_t) and per method,
// facets, fragments, layers, the static rule's trim (S_t alone, Method::buildTrim) and the
// dynamic rule's (S_t + S_r through DynTrimRunner, with and without culling the unmoved
// reference copies), GPU times interleaved in one run, every answer checked against the CPU
// references. One implementation for `strata-anim render --table` and `vkbench
// --trim-dynamic` (tools/vkbench/lib: a small hook).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "method.h"
#include "scene/scene.h"
#include "scene/trim_dynamic.h"

namespace strata::passes {

/// The methods of the table, in order: a row's static part runs where the method has a trim
/// variant (Method::buildTrim), its dynamic part where DynTrimRunner accepts it: the capture
/// itself where it keeps lists, and for the static peeling rows trim_f2b / trim_dual their
/// dynamic-rule peeling counterparts trimdyn_f2b / trimdyn_dual.
/// Adding a method to the table is one entry here.
inline const std::vector<std::string>& dynTableMethods() {
  static const std::vector<std::string> m = {"ab_fixed", "ab_linked", "trim_f2b", "trim_dual"};
  return m;
}

/// A model of the table: S_r (the stroke script's first frame) and S_t (its last).
struct DynTableModel {
  std::string name;
  Mesh reference, current;
};

/// The surface a stroke script deforms: an OBJ or PLY file, builtin:sphere[?segments=N] (the
/// unit sphere, 48 segments by default), builtin:torus[?level=L] (the subdivided B-spline
/// torus of builtin:nurbs, level 0..6, default 2). Normals computed where missing;
/// InputError naming `spec` for a bad one.
Mesh loadDynMesh(const std::string& spec);

/// A camera that frames every given frame's vertices (the wider horizontal axis across).
Camera dynFrameCamera(const std::vector<std::vector<glm::vec3>>& frames, float aspect);

struct DynTableOptions {
  uint32_t width = 512, height = 384;
  MethodParams params;  // pool / slots for the captures (both scenes)
  DynamicRule rule = DynamicRule::Confluent;
  TrimRule staticRule = TrimRule::Border;
  uint32_t runs = 5;  // timed runs per variant (after one warm-up), interleaved
  std::vector<std::string> methods = dynTableMethods();
};

struct DynTableRow {
  std::string model, method;
  uint64_t facets = 0;            // S_t's triangles
  uint64_t fragments = 0;         // S_t alone (the static trim's input)
  uint32_t layers = 0;            // most fragments per pixel, S_t alone
  uint64_t dynFragments = 0;      // S_t + S_r as captured: the unmoved triangles once
  uint64_t dynFragmentsBoth = 0;  // S_t + S_r with every reference copy drawn (no culling)
  uint32_t dynLayers = 0;         // most fragments per pixel of S_t + S_r as captured
  bool hasStatic = false, hasDynamic = false;
  std::string staticWhy, dynamicWhy;                      // why a part is missing
  double staticMs = 0, dynamicMs = 0, dynamicBothMs = 0;  // medians, whole graph
  uint32_t staticPasses = 0, dynamicPasses = 0;           // geometry passes (peeling), 0 otherwise
  uint64_t staticFlagged = 0, staticWrong = 0, dynamicFlagged = 0, dynamicWrong = 0;
};

/// Runs every method of `o` on every model. GPU time medians; a part a method lacks is left
/// out with the reason. Wrong pixels are counted, not thrown (the caller decides).
std::vector<DynTableRow> runDynTable(gpu::Context& ctx, const std::vector<DynTableModel>& models, const Scene& base,
                                     const DynTableOptions& o);
/// The same with a camera per model that frames both its frames (dynFrameCamera).
std::vector<DynTableRow> runDynTable(gpu::Context& ctx, const std::vector<DynTableModel>& models,
                                     const DynTableOptions& o);

/// Console table (ratios: dynamic / static of the row, and static to the first method's of
/// the model) and CSV (one line per row, header first).
void printDynTable(std::FILE* out, const std::vector<DynTableRow>& rows, const DynTableOptions& o);
void writeDynTableCsv(const std::string& path, const std::vector<DynTableRow>& rows);

}  // namespace strata::passes
