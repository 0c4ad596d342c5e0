#version 460
// Geometry pass `trim_layer_dual` of the trim variants (passes/peel/peel_table.cpp lists which
// variants draw it; thesis 8.1.2). No hardware depth test: the layers are found and counted
// with 32-bit storage atomics (the thesis's MAX / ADD blending), coplanar ones included.
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "trim_peel_state.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  bool front = fragmentFrontFacing(f);
  // One iteration: every fragment of layer F is counted (+1 front facing, -1 back facing, in
  // two counters) and gives the layer's smallest primitive id with its facing; the depths behind it give the
  // next layer (DUAL, 2.4.2: the same at the back end B, and the next min-max pair strictly
  // between F and B). Pixels that have their answer have F = kNone and stop here (the lock).
  uint F = TSTATE(p, T_F);
  if (F == kNone) return;
  if (z == F) {
    atomicAdd(TSTATE(p, front ? T_FF : T_FB), 1u);
    atomicMin(TSTATE(p, T_FKEY), keyOf(id, front));
    return;
  }
  uint B = TSTATE(p, T_B);  // kNone: the back end has handed over to the front walk
  if (B > F && z == B) {
    atomicAdd(TSTATE(p, front ? T_BF : T_BB), 1u);
    atomicMin(TSTATE(p, T_BKEY), keyOf(id, front));
  } else if (z > F && z < B) {
    atomicMin(TSTATE(p, T_NEXTF), z);
    atomicMax(TSTATE(p, T_NEXTB), z);
  }
}
