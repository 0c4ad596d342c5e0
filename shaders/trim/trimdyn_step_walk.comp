#version 460
// Per-pixel step `trimdyn_step_walk` of the dynamic-rule trim variants (passes/peel/
// peel_table.cpp; shaders/include/trimdyn_step_common.glsl says what a pixel computes):
// after the layer pass, layer F is one depth group of Alg. 8.13's walk: the clip plane's
// cap decisions in front of it, each surface's group update (dynWalkGroup: pr.count,
// pr.class from the kept bit vector, pc.class by the dynamic rule, the new reference
// classes, the homogeneous rule's violations), the combined class (Alg. 8.14), and the
// trim: the layer's first S_t fragment where the combined class changes (CL_a != CL_b).
#extension GL_GOOGLE_include_directive : require
#include "trimdyn_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  uint F = TSTATE(p, T_F);
  if (F != kNone) {
    worked = true;
    bool settled = dynFrontLayer(p, F);
    uint next = TSTATE(p, T_NEXTF);
    if (next == kNone) dynFinish(p, true);
    else if (settled) dynFinish(p, false);
    else {
      TSTATE(p, T_F) = next;
      more = true;
    }
    dynClearLayer(p);
  }
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
