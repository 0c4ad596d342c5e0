#version 460
// Geometry pass `trim_index` of the trim variants (passes/peel/peel_table.cpp lists which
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
  // Alg. 8.9 IndexClassificationStatic, pass 1 of trim_2pass: the point index at p.depth =
  // the clip depth, by additive counting of the fragments at or in front of it (ADD blending
  // in the thesis, storage atomics here; no depth test, no sorting); the nearest depth behind
  // it for pass 2; and the whole signed count (open surfaces).
  // Far plane: the fragments in front of it give w there (for the cap) and the closest one.
  if (beforeWalk(p, z) || (kTrimClip == kClipFar && !pastWalkEnd(p, z))) atomicAdd(TSTATE(p, front ? T_FF : T_FB), 1u);
  if (!beforeWalk(p, z) && !pastWalkEnd(p, z)) atomicMin(TSTATE(p, T_F), z);
  atomicAdd(TSTATE(p, front ? T_TF : T_TB), 1u);
}
