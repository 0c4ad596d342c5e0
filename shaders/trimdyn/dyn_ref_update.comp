#version 460
// A frame that starts a new sequence of concurrent disjoint deformations becomes the
// reference frame S_r (Alg. 8.11 lines 2-5): after its capture, S_t's vertices (object 0's
// range) are copied into S_r's (object 1's). Other frames leave S_r as it is. tp[2] is the
// frame kind of shaders/include/trim_dynamic.glsl (0 first frame, 1 follow, 2 reference).
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
layout(local_size_x = 64) in;
layout(set = kSetFrame, binding = kBindingDynVertices, std430) buffer Vertices { uint vtx[]; };
layout(set = kSetFrame, binding = kBindingDynTriangles, std430) readonly buffer Triangles { uint idx[]; };
layout(set = kSetFrame, binding = kBindingDynState, std430) buffer State { uint ds[]; };
layout(set = kSetFrame, binding = kBindingDynParams, std430) readonly buffer Params { uint tp[]; };
layout(push_constant) uniform Push {
  uint curFirst, refFirst, count, classOffset, indexOffset;
} pc;

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count || tp[2] == 1u) return;
  for (uint k = 0u; k < 6u; ++k) vtx[6u * (pc.refFirst + v) + k] = vtx[6u * (pc.curFirst + v) + k];
}
