#version 460
// Per-pixel step `peel_step_kb` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // F2B-LL / -FP / -KB: the layer of this iteration is finished in one go.
  uint n = STATE(p, W_CNTF);
  if (n > 0u) {
    for (uint i = 0u; i < kArrayLength; ++i) {
      Fragment f = loadSlot(p, i);
      if (f.z != 0u) keepFragment(p, f, false);
      clearSlot(p, i);
    }
    STATE(p, W_LAST) = STATE(p, W_NEXTF);
    STATE(p, W_STARTED) = 1u;
    STATE(p, W_CNTF) = 0u;
    worked = more = true;
  }
  finishStep(p, worked, more);
}
