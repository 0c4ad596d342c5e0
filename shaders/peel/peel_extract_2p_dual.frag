#version 460
// Geometry pass `peel_extract_2p_dual` of the peeling family (passes/peel/peel_table.cpp lists which
// variants draw it; shaders/include/peel_state.glsl documents the state words).
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "peel_state.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  // Alg. 6.3, extraction pass: the colours of id_min and id_max at the layer, and the next
  // layer (the min depth behind it) once the counter says this one is done (<= 2 left).
  uint F = STATE(p, W_F);
  if (z == F) {
    if (id == STATE(p, W_NFLO)) storeSlot(p, 0u, f);
    if (id == STATE(p, W_NFHI)) storeSlot(p, 1u, f);
  }
  // DUAL-2P (6.2.2): the same at the back end; the depths strictly between F and B give the
  // next min-max pair.
  uint B = STATE(p, W_B);
  if (B > F) {
    if (z == B) {
      if (id == STATE(p, W_NBLO)) storeSlot(p, 2u, f);
      if (id == STATE(p, W_NBHI)) storeSlot(p, 3u, f);
    } else if (z > F && z < B) {
      atomicMin(STATE(p, W_NEXTF), z);
      atomicMax(STATE(p, W_NEXTB), z);
    }
  }
}
