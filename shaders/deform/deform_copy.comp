#version 460
// The smoothing iteration's scratch positions back into the vertex buffer.
#extension GL_GOOGLE_include_directive : require
#include "deform_common.glsl"

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  uint b = 6u * (pc.first + v);
  vtx[b] = tmp[3u * v];
  vtx[b + 1u] = tmp[3u * v + 1u];
  vtx[b + 2u] = tmp[3u * v + 2u];
}
