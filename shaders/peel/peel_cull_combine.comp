#version 460
// Geometry culling (thesis 6.4), after iteration i: object o is drawn in iteration i+1 only if
// the iteration runs, o was drawn in iteration i (culled objects stay culled: the query
// results are reused) and its bounding box query passed samples. Non-cullable objects (a box
// crossing the near or far plane) skip the query test. Conditional rendering does not nest,
// so each object's word combines the iteration's predicate with its own. The words of
// iteration i and i + 1 are two buffers (ping-pong): each is written once and read after.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "peel_state.glsl"
layout(set = kSetFrame, binding = kBindingCullBoxSamples, std430) readonly buffer BoxSamples { uint boxSamples[]; };
layout(set = kSetFrame, binding = kBindingCullObjectPredicates, std430) readonly buffer ObjectPredicates { uint objectPredicates[]; };  // iteration i's
layout(set = kSetFrame, binding = kBindingCullNextPredicates, std430) writeonly buffer NextPredicates { uint nextPredicates[]; };    // i + 1's
layout(set = kSetFrame, binding = kBindingCullCullable, std430) readonly buffer Cullable { uint cullable[]; };
layout(push_constant) uniform Params { uint objects, iteration; } params;
void main() {
  uint o = gl_GlobalInvocationID.x;
  if (o >= params.objects) return;
  bool iterationRuns = sharedCounters[kPredicateBase + params.iteration + 1u] != 0u;
  bool visible = cullable[o] == 0u || boxSamples[o] != 0u;
  bool was = objectPredicates[o] != 0u;
  nextPredicates[o] = (iterationRuns && was && visible) ? 1u : 0u;
  if (iterationRuns && was && !visible) atomicAdd(stats.culledDraws, 1u);
  if (iterationRuns && !was) atomicAdd(stats.culledDraws, 1u);
}
