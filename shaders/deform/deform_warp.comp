#version 460
// Linear space warp (thesis 8.2, the "magnet"): every active stroke moves vertex v by its
// attenuated weight (geodesic falloff x angle weighting, anim::strokeFields) times this
// frame's step; vertices with weight 0 keep their position bit for bit.
#extension GL_GOOGLE_include_directive : require
#include "deform_common.glsl"

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  uint b = 6u * (pc.first + v);
  precise vec3 p = position(v);
  for (uint s = 0u; s < sp[1]; ++s) {
    float w = strokeWeight(s, v);
    if (!strokeActive(s) || w == 0.0) continue;
    precise vec3 d = w * strokeStep(s);
    p = p + d;
  }
  vtx[b] = p.x;
  vtx[b + 1u] = p.y;
  vtx[b + 2u] = p.z;
}
