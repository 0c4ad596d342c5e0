#version 460
// Layer pass of the dynamic-rule trim variants (passes/peel/peel_table.cpp: trimdyn_f2b;
// thesis 8.1.2, Alg. 8.12-8.13 on peeling). No hardware depth test: every fragment of the
// layer F (one depth: coplanar fragments are one crossing) adds +-1 to its surface's S_t
// and / or S_r sum by its frame.class (Alg. 8.12, ADD blending), marks what the layer holds
// and gives the smallest primitive id of its S_t fragments (atomicMin); the depths behind F
// give the next layer. Pixels that have their answer have F = kNone and stop here.
#extension GL_GOOGLE_include_directive : require
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "trimdyn_peel_state.glsl"

void main() {
  uint p = pixelIndex();
  uint F = TSTATE(p, T_F);
  if (F == kNone) return;
  Fragment f = makeFragment();
  uint s;
  uint c = dynFrameClass(f, s);
  if (c == kDynSkip) return;
  uint z = f.x;
  if (z == F) {
    uint w = fragmentFrontFacing(f) ? 1u : 0xffffffffu;
    uint has = 0u;
    if (c != 1u) {  // in S_r (frame.class 0 or 2)
      atomicAdd(DSTATE(p, s, D_LWR), w);
      has |= c == 0u ? 6u : 2u;
    }
    if (c != 0u) {  // in S_t (frame.class 1 or 2)
      atomicAdd(DSTATE(p, s, D_LWC), w);
      has |= 1u;
      atomicMin(TSTATE(p, D_LCUR), fragmentPrimitive(f));
    }
    atomicOr(DSTATE(p, s, D_LHAS), has);
  } else if (z > F) {
    atomicMin(TSTATE(p, T_NEXTF), z);
  }
}
