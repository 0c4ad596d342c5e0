// The deformation pass's input from a stroke script and its fields (engine/anim/deform_tool.h):
// header-only, since strata_passes does not link strata_anim; the callers (strata-anim render,
// the tests) link both.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "anim/deform_tool.h"
#include "deform/deform_pass.h"
#include "scene/mesh.h"

namespace strata::passes {

inline DeformInput deformInputOf(const Mesh& mesh, const anim::StrokeScript& script,
                                 const std::vector<anim::StrokeField>& fields) {
  DeformInput in;
  in.vertexCount = static_cast<uint32_t>(mesh.positions.size());
  in.indices = mesh.indices;
  for (std::size_t k = 0; k < script.strokes.size(); ++k) {
    const anim::Stroke& st = script.strokes[k];
    DeformStroke d;
    for (int c = 0; c < 3; ++c) d.displacement[c] = static_cast<float>(st.displacement[c]);
    d.radius = static_cast<float>(st.radius);
    d.firstFrame = static_cast<uint32_t>(st.firstFrame);
    d.lastFrame = static_cast<uint32_t>(st.lastFrame);
    d.smooth = static_cast<uint32_t>(st.smooth);
    d.weight = fields[k].weight;
    d.distance = fields[k].distance;
    in.strokes.push_back(std::move(d));
  }
  return in;
}

}  // namespace strata::passes
