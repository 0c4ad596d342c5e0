#version 460
// Per-pixel step `peel_step_3p` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // F2B-3P: two fragments of the layer per iteration; the layer is finished when the counter
  // had at most two left, else the identifier window narrows to (id_min, id_max).
  if (STATE(p, W_CNTF) > 0u) {
    if (takeFrontPair(p)) {
      STATE(p, W_LAST) = STATE(p, W_NEXTF);
      STATE(p, W_STARTED) = 1u;
    }
    worked = more = true;
  }
  finishStep(p, worked, more);
}
