#version 460
// Per-pixel step `trim_step_classify` of the trim variants (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/trim_step_common.glsl says what a pixel computes).
#extension GL_GOOGLE_include_directive : require
#include "trim_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // trim_2pass, after Alg. 8.9: p.class = static_rule(p.index). Near plane, interior, capping:
  // the plane; no fragment in the walk: nothing (far plane: the cap if the walk ends inside);
  // else pass 2 finds the closest one.
  int w = int(TSTATE(p, T_FF)) - int(TSTATE(p, T_FB));
  TSTATE(p, T_WF) = uint(w);
  if (capAtStart(p, w)) trimFinish(p, kTrimPickCap, 0u);
  else if (TSTATE(p, T_F) == kNone) trimFinish(p, capAtEnd(p, w) ? kTrimPickCap : kTrimPickNone, 0u);
  else more = true;
  clearLayerWords(p);
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
