#version 460
// The geometry passes of the trim variants that are their own pass nodes (passes/peel:
// trim_f2b, trim_dual, trim_2pass; thesis 8.1.2), one PASS_* define each. No hardware depth
// test: the layers are found and counted with 32-bit storage atomics (the thesis's MAX / ADD
// blending), so every fragment of a layer is counted, coplanar ones included.
#extension GL_GOOGLE_include_directive : require
// These passes pick their own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "trim_peel_state.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  bool front = fragmentFrontFacing(f);
#if defined(PASS_TRIM_INIT)
  // Initial pass of the peeling variants: the nearest layer (DUAL: and the farthest), and the
  // pixel's whole signed count (Alg. 8.9 with p.depth = infinity): w behind the last layer,
  // which starts DUAL's back end and flags open surfaces (w != 0 at the far end).
  atomicMin(TSTATE(p, T_F), z);
#if defined(DUAL)
  atomicMax(TSTATE(p, T_B), z);
#endif
  atomicAdd(TSTATE(p, front ? T_TF : T_TB), 1u);
#elif defined(PASS_TRIM_LAYER)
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
#if defined(DUAL)
  uint B = TSTATE(p, T_B);  // kNone: the back end has handed over to the front walk
  if (B > F && z == B) {
    atomicAdd(TSTATE(p, front ? T_BF : T_BB), 1u);
    atomicMin(TSTATE(p, T_BKEY), keyOf(id, front));
  } else if (z > F && z < B) {
    atomicMin(TSTATE(p, T_NEXTF), z);
    atomicMax(TSTATE(p, T_NEXTB), z);
  }
#else
  if (z > F) atomicMin(TSTATE(p, T_NEXTF), z);
#endif
#elif defined(PASS_TRIM_INDEX)
  // Alg. 8.9 IndexClassificationStatic, pass 1 of trim_2pass: the point index at p.depth =
  // the clip depth, by additive counting of the fragments at or in front of it (ADD blending
  // in the thesis, storage atomics here; no depth test, no sorting); the nearest depth behind
  // it for pass 2; and the whole signed count (open surfaces).
  // Far plane: the fragments in front of it give w there (for the cap) and the closest one.
  if (beforeWalk(p, z) || (kTrimClip == kClipFar && !pastWalkEnd(p, z))) atomicAdd(TSTATE(p, front ? T_FF : T_FB), 1u);
  if (!beforeWalk(p, z) && !pastWalkEnd(p, z)) atomicMin(TSTATE(p, T_F), z);
  atomicAdd(TSTATE(p, front ? T_TF : T_TB), 1u);
#elif defined(PASS_TRIM_CLOSEST)
  // Alg. 8.10 ClosestRender, pass 2 of trim_2pass: the closest fragment after p.depth. The
  // Z-test of the thesis keeps an arbitrary one of coplanar closest fragments; here the
  // depth comes from pass 1 and the smallest primitive id at it is kept.
  if (TSTATE(p, T_DONE) == 0u && z == TSTATE(p, T_F)) atomicMin(TSTATE(p, T_FKEY), keyOf(id, front));
#elif defined(PASS_TRIM_SHADE)
  // After the walk: the shown fragment (unique: its primitive id at its depth) leaves its
  // colour for the output pass.
  if (TSTATE(p, T_DONE) != 0u && z == TSTATE(p, T_PICKZ) && id == TSTATE(p, T_PICK)) TSTATE(p, T_COLOR) = f.y;
#else
#error "no PASS_ selected"
#endif
}
