#version 460
// Geometry pass `peel_count_2p_dual` of the peeling family (passes/peel/peel_table.cpp lists which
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
  // Alg. 6.3, counting pass (F2B-2P; DUAL-2P does both ends): at the layer's depth, the
  // fragments whose id lies in (id_min^{i-1}, id_max^{i-1}) give id_min^i, id_max^i and the
  // counter.
  if (z == STATE(p, W_F) && id > STATE(p, W_FLO) && id < STATE(p, W_FHI)) {
    atomicMin(STATE(p, W_NFLO), id);
    atomicMax(STATE(p, W_NFHI), id);
    atomicAdd(STATE(p, W_CNTF), 1u);
  }
  uint F = STATE(p, W_F), B = STATE(p, W_B);
  if (B > F && z == B && id > STATE(p, W_BLO) && id < STATE(p, W_BHI)) {
    atomicMin(STATE(p, W_NBLO), id);
    atomicMax(STATE(p, W_NBHI), id);
    atomicAdd(STATE(p, W_CNTB), 1u);
  }
}
