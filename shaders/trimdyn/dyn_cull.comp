#version 460
// Culling the reference copies of unmoved triangles before the capture (thesis 8.1.2: a
// primitive of frame.class 2 belongs to both frames and is drawn once, carrying class 2).
// The captured scene draws S_r (object 1) from its own index range of the scene's index
// buffer; this pass rewrites that range per frame: a triangle whose frame.class is 2 (its
// three vertices bit for bit equal in S_t and S_r, dyn_classify.comp) becomes degenerate (its
// first vertex three times: zero area, so the rasterizer makes no fragment), a moved one gets
// its vertices back. gl_PrimitiveID still counts every triangle, so primitive ids, and with
// them the frame.class lookup of the resolve, are unchanged; S_t's copy (object 0) carries
// class 2 for both frames. mode 1 (restore) writes every triangle back, after the last
// geometry pass, so the scene's index buffer is as uploaded between runs (the CPU reference
// and other graphs draw it). passes/trim/dyn_trim.cpp.
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
layout(local_size_x = 64) in;
layout(set = kSetFrame, binding = kBindingDynTriangles, std430) readonly buffer Triangles { uint idx[]; };
layout(set = kSetFrame, binding = kBindingDynState, std430) readonly buffer State { uint ds[]; };
layout(set = kSetFrame, binding = kBindingDynDrawIndices, std430) writeonly buffer DrawIndices { uint drawIdx[]; };
layout(push_constant) uniform Push {
  uint curFirst, refFirst, count, classOffset, indexOffset, drawFirst, mode;
} pc;

void main() {
  uint t = gl_GlobalInvocationID.x;
  if (t >= pc.count) return;
  bool unmoved = pc.mode == 0u && ds[pc.classOffset + t] == 2u;
  uint a = idx[pc.indexOffset + 3u * t];
  for (uint c = 0u; c < 3u; ++c) drawIdx[pc.drawFirst + 3u * t + c] = unmoved ? a : idx[pc.indexOffset + 3u * t + c];
}
