#version 460
// Area/angle-weighted vertex normals (thesis 8.2, "weighted vertex normal recomputation"):
// each incident face's normal weighted by its area times the corner angle at the vertex
// (anim::weightedNormals computes the same on the CPU).
#extension GL_GOOGLE_include_directive : require
#include "deform_common.glsl"

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  vec3 acc = vec3(0.0);
  for (uint i = vf[v]; i < vf[v + 1u]; ++i) {
    uint t = vf[pc.count + 1u + i];
    uint c[3] = uint[3](idx[3u * t], idx[3u * t + 1u], idx[3u * t + 2u]);
    vec3 a = position(c[0]), b = position(c[1]), cc = position(c[2]);
    vec3 cr = cross(b - a, cc - a);  // twice the area, along the face normal
    uint k = c[0] == v ? 0u : (c[1] == v ? 1u : 2u);
    vec3 e1 = position(c[(k + 1u) % 3u]) - position(c[k]);
    vec3 e2 = position(c[(k + 2u) % 3u]) - position(c[k]);
    float l = length(e1) * length(e2);
    float angle = l > 0.0 ? acos(clamp(dot(e1, e2) / l, -1.0, 1.0)) : 0.0;
    acc += angle * cr;
  }
  float l = length(acc);
  vec3 n = l > 0.0 ? acc / l : vec3(0.0, 0.0, 1.0);
  uint b = 6u * (pc.first + v);
  vtx[b + 3u] = n.x;
  vtx[b + 4u] = n.y;
  vtx[b + 5u] = n.z;
}
