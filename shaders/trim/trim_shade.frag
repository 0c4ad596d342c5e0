#version 460
// Geometry pass `trim_shade` of the trim variants (passes/peel/peel_table.cpp lists which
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
  // After the walk: the shown fragment (unique: its primitive id at its depth) leaves its
  // colour for the output pass.
  if (TSTATE(p, T_DONE) != 0u && z == TSTATE(p, T_PICKZ) && id == TSTATE(p, T_PICK)) TSTATE(p, T_COLOR) = f.y;
}
