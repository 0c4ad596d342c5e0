#version 460
// Per-pixel step `peel_step_dual_2p` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // DUAL-2P (6.2.2): F2B-2P at both ends. An end whose counter had at most two left moves to
  // the next min (front) / max (back) strictly between them; with nothing between, a back
  // end still peeling becomes the front one.
  uint F = STATE(p, W_F);
  if (F != kNone) {
    uint B = STATE(p, W_B);
    bool backActive = B > F;
    uint nf = STATE(p, W_CNTF), nb = STATE(p, W_CNTB);
    uint flo = STATE(p, W_NFLO), fhi = STATE(p, W_NFHI), blo = STATE(p, W_NBLO), bhi = STATE(p, W_NBHI);
    if (nf > 0u) keep(p, 0u, false);
    if (nf > 0u && fhi != flo) keep(p, 1u, false);
    if (backActive && nb > 0u) keep(p, 2u, true);
    if (backActive && nb > 0u && bhi != blo) keep(p, 3u, true);
    for (uint i = 0u; i < 4u; ++i) clearSlot(p, i);
    bool frontDone = nf <= 2u, backDone = !backActive || nb <= 2u;
    uint nextF = STATE(p, W_NEXTF), nextB = STATE(p, W_NEXTB);
    bool between = backActive && nextF != kNone;
    uint newF = F, newB = B;
    uint wflo = frontDone ? 0u : flo, wfhi = frontDone ? kNone : fhi;
    uint wblo = backDone ? 0u : blo, wbhi = backDone ? kNone : bhi;
    if (frontDone && backDone) {
      newF = between ? nextF : kNone;
      newB = between ? nextB : 0u;
    } else if (frontDone) {  // the back end goes on
      if (between) {
        newF = nextF;
      } else {
        newF = B;
        newB = B;  // one end left: it peels as the front
        wflo = wblo;
        wfhi = wbhi;
      }
    } else if (!backDone) {
      // both go on
    } else {  // the front goes on, the back moves inwards
      newB = between ? nextB : F;
    }
    STATE(p, W_F) = newF;
    STATE(p, W_B) = newB;
    STATE(p, W_FLO) = wflo;
    STATE(p, W_FHI) = wfhi;
    STATE(p, W_BLO) = newB > newF ? wblo : 0u;
    STATE(p, W_BHI) = newB > newF ? wbhi : kNone;
    STATE(p, W_NEXTF) = kNone;
    STATE(p, W_NEXTB) = 0u;
    STATE(p, W_NFLO) = kNone;
    STATE(p, W_NFHI) = 0u;
    STATE(p, W_NBLO) = kNone;
    STATE(p, W_NBHI) = 0u;
    STATE(p, W_CNTF) = 0u;
    STATE(p, W_CNTB) = 0u;
    worked = true;
    more = newF != kNone;
  }
  finishStep(p, worked, more);
}
