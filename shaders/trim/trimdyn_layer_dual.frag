#version 460
// Layer pass of trimdyn_dual (passes/peel/peel_table.cpp; thesis 8.1.2, DUAL 2.4.2): as
// trimdyn_layer.frag at the front layer F, the same at the back layer B (while B > F), and
// the next min-max pair strictly between them. B = kNone: no back end (the frames that
// keep their classes walk front to back only).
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
  uint z = f.x, B = TSTATE(p, T_B);
  bool atF = z == F, atB = B != kNone && B > F && z == B;
  if (atF || atB) {
    uint w = fragmentFrontFacing(f) ? 1u : 0xffffffffu;
    uint has = 0u;
    if (c != 1u) {  // in S_r (frame.class 0 or 2)
      atomicAdd(lockWords[atF ? dWord(p, s, D_LWR) : bWord(p, s, D_LWRB)], w);
      has |= c == 0u ? 6u : 2u;
    }
    if (c != 0u) {  // in S_t (frame.class 1 or 2)
      atomicAdd(lockWords[atF ? dWord(p, s, D_LWC) : bWord(p, s, D_LWCB)], w);
      has |= 1u;
      atomicMin(lockWords[stateIndex(p, atF ? D_LCUR : D_LCURB)], fragmentPrimitive(f));
    }
    atomicOr(lockWords[atF ? dWord(p, s, D_LHAS) : bWord(p, s, D_LHASB)], has);
  } else if (z > F && z < B) {  // B = kNone: every depth behind F
    atomicMin(TSTATE(p, T_NEXTF), z);
    if (B != kNone) atomicMax(TSTATE(p, T_NEXTB), z);
  }
}
