#version 460
// frame.class of every triangle (thesis 8.1.2): 2 where its three vertices are bit for bit
// equal in S_t (object 0's vertex range) and S_r (object 1's), else 1 (moved since the
// reference frame). Written into the dynamic trim state (shaders/include/trim_dynamic.glsl)
// after its per-pixel words; passes/trim/dyn_trim.cpp.
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
layout(local_size_x = 64) in;
layout(set = kSetFrame, binding = kBindingDynVertices, std430) readonly buffer Vertices { uint vtx[]; };  // 6 words per vertex
layout(set = kSetFrame, binding = kBindingDynTriangles, std430) readonly buffer Triangles { uint idx[]; };
layout(set = kSetFrame, binding = kBindingDynState, std430) buffer State { uint ds[]; };
layout(set = kSetFrame, binding = kBindingDynParams, std430) readonly buffer Params { uint tp[]; };
layout(push_constant) uniform Push {
  uint curFirst, refFirst, count, classOffset, indexOffset;
} pc;

void main() {
  uint t = gl_GlobalInvocationID.x;
  if (t >= pc.count) return;
  bool moved = false;
  for (uint c = 0u; c < 3u; ++c) {
    uint v = idx[pc.indexOffset + 3u * t + c];
    for (uint k = 0u; k < 3u; ++k) moved = moved || vtx[6u * (pc.curFirst + v) + k] != vtx[6u * (pc.refFirst + v) + k];
  }
  ds[pc.classOffset + t] = moved ? 1u : 2u;
}
