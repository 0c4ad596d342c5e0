// The deformation tool's passes (thesis 8.2; passes/deform/deform_pass.h): S_t's vertices in
// SceneGpu's layout (6 floats per vertex: position, normal) from `first`, the per-stroke
// fields (weights, then geodesic distances, strokes x vertices floats), the mesh graph (CSR
// vertex neighbours, CSR vertex faces, triangles) and the frame's stroke words (host-written):
//   sp[0] smoothing iterations this frame, sp[1] strokes;
//   stroke s at 4 + 8 s: active, radius, dx, dy, dz (this frame's step), smooth.
#include "strata_abi.glsl"
layout(local_size_x = 64) in;
layout(set = kSetFrame, binding = kBindingDeformVertices, std430) buffer Vertices { float vtx[]; };
layout(set = kSetFrame, binding = kBindingDeformScratch, std430) buffer Scratch { float tmp[]; };
layout(set = kSetFrame, binding = kBindingDeformFields, std430) readonly buffer Fields { float field[]; };
layout(set = kSetFrame, binding = kBindingDeformAdjacency, std430) readonly buffer Adjacency { uint adj[]; };     // V + 1 offsets, then neighbours
layout(set = kSetFrame, binding = kBindingDeformVertexFaces, std430) readonly buffer VertexFaces { uint vf[]; };   // V + 1 offsets, then faces
layout(set = kSetFrame, binding = kBindingDeformTriangles, std430) readonly buffer Triangles { uint idx[]; };
layout(set = kSetFrame, binding = kBindingDeformStrokes, std430) readonly buffer Strokes { uint sp[]; };
layout(push_constant) uniform Push {
  uint first, count, strokes, iteration;
} pc;

vec3 position(uint v) {
  uint b = 6u * (pc.first + v);
  return vec3(vtx[b], vtx[b + 1u], vtx[b + 2u]);
}
bool strokeActive(uint s) { return sp[4u + 8u * s] != 0u; }
float strokeRadius(uint s) { return uintBitsToFloat(sp[5u + 8u * s]); }
vec3 strokeStep(uint s) {
  return vec3(uintBitsToFloat(sp[6u + 8u * s]), uintBitsToFloat(sp[7u + 8u * s]), uintBitsToFloat(sp[8u + 8u * s]));
}
uint strokeSmooth(uint s) { return sp[9u + 8u * s]; }
float strokeWeight(uint s, uint v) { return field[s * pc.count + v]; }
float strokeDistance(uint s, uint v) { return field[(pc.strokes + s) * pc.count + v]; }
