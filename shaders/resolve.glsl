#version 460
// Resolve: one capture include (how to fetch a pixel's fragments) and one effect include
// (what to do with the sorted list), chosen by -DCAPTURE_* and -DEFFECT_* when
// shaders/CMakeLists.txt compiles this file into resolve_<capture>_<effect>.comp.spv.
// N captures x M effects cost N + M pieces of code.
#extension GL_GOOGLE_include_directive : require
#if defined(CAPTURE_KB_MDT64)
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#endif
#if defined(STRATA_RESOLVE_SUBGROUP)
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#endif
#include "strata_abi.glsl"  // binding and constant ids (shaders/abi/storage_abi.json)
layout(local_size_x = 8, local_size_y = 8) in;

layout(constant_id = kSpecMaxFragments) const uint kMaxFragments = 256u;  // local list capacity
layout(constant_id = kSpecKeepNearest) const uint kKeepNearest = 0xffffffffu;  // kb_ab_*: the k nearest of the full list

#include "fragment.glsl"
Fragment list[kMaxFragments];

layout(set = kSetFrame, binding = kBindingResolveImage, rgba8) uniform writeonly image2D outImage;
#if defined(EFFECT_TRIM) || defined(EFFECT_CSG) || defined(EFFECT_COLLIDE) || defined(EFFECT_TRIMDYN)
#define EFFECT_TRIM_FAMILY
// Trim, CSG, collide (shaders/include/trim_effect.glsl): the per-pixel pick of
// engine/scene/trim.h, the collide pair bits, and the effect's parameter words.
layout(set = kSetFrame, binding = kBindingResolvePicks, std430) writeonly buffer Picks { uvec2 picks[]; };
layout(set = kSetFrame, binding = kBindingResolveTrimParams, std430) readonly buffer TrimParams { uint tp[]; };
#if defined(EFFECT_TRIMDYN)
// Dynamic rules (shaders/include/trim_dynamic.glsl): the kept reference-frame bit vectors
// and the per-triangle frame.class (passes/trim/dyn_trim.h).
layout(set = kSetFrame, binding = kBindingResolveDynState, std430) buffer DynState { uint ds[]; };
#else
layout(set = kSetFrame, binding = kBindingResolvePairs, std430) writeonly buffer Pairs { uvec2 pairs[]; };
#endif
#else
layout(set = kSetFrame, binding = kBindingResolveDigests, std430) writeonly buffer Digests { uvec4 digests[]; };
#endif
layout(push_constant) uniform ResolveParams {
  vec4 background;
  uint width;
  uint height;
  uint layer;  // layer view: which layer; heat map: the count shown as red
  uint pad;
} rp;
uint pixel;
// Whether list[0..n) is every fragment of the pixel, and whether it is at least the nearest
// ones (a k-buffer's k, kb_ab_*'s k of a whole list): set before applyEffect.
bool gListComplete = true;
bool gListNearest = true;

#include "capture_fetch.glsl"
#include "sort.glsl"
// The effects that walk the sorted list once, in order, read from the capture only the words
// of each fragment they use (sortedWord) instead of a copy in list[] (issue 17: the copy was a
// 4-word scatter and gather per fragment through scratch memory on lavapipe); the others get
// list[]. SORTED_COLOR(i) is the colour word and SORTED_ORDER(i) the (depth, primitive id)
// words of the i-th sorted fragment.
#if defined(STRATA_SORT_NODES) && (defined(EFFECT_OIT) || defined(EFFECT_OVER) || defined(EFFECT_DIGEST))
const bool kEffectReadsSorted = true;
#define SORTED_COLOR(i) sortedWord(i, 1u)
#define SORTED_ORDER(i) uvec2(sortedWord(i, 0u), sortedWord(i, 2u))
#else
const bool kEffectReadsSorted = false;
#define SORTED_COLOR(i) list[i].y
#define SORTED_ORDER(i) list[i].xz
#endif
#include "effects.glsl"

// A k-buffer reports the k nearest: the rest of a complete A-buffer list is dropped by
// design. A list cut at kMaxFragments (stored > n) may lack some of the k nearest: the cut
// stays counted (stored - n) so that the digest reports it as resolve overflow (issue 18).
// Returns the list the effect gets: (n, stored) with the k nearest kept.
uvec2 keepNearest(uint n, uint stored) {
  return n > kKeepNearest ? uvec2(kKeepNearest, kKeepNearest + (stored - n)) : uvec2(n, stored);
}

// The effect over pixel `pixel`'s sorted list of n fragments (`stored` in the capture): sets
// whether the list is whole and whether it is the nearest ones, then applies the effect.
vec4 effectOfSortedList(uint n, uint stored) {
  gListComplete = n == stored && stored >= fragmentsReceived(pixel, stored);
  gListNearest = gListComplete || kCaptureKeepsNearest;
  uvec2 kept = keepNearest(n, stored);
  if (kept.x < n) gListComplete = false;  // still the nearest k when the list was whole
  return applyEffect(kept.x, kept.y);
}

#if defined(STRATA_RESOLVE_SUBGROUP) && defined(CAPTURE_SPAN) && (defined(EFFECT_OIT) || defined(EFFECT_OVER) || defined(EFFECT_DIGEST))
#include "resolve_subgroup.glsl"  // measurement variant: the 8 lanes of a subgroup sort one list at a time
#else
void main() {
  // Each 8-lane batch of lavapipe (subgroup) takes a 2 x 4 block of the 8 x 8 tile instead
  // of a row of 8 (issue 17: the same instruction count under callgrind, 3-10 % less time
  // in interleaved runs on the default scene; docs/PERFORMANCE.md).
  uint l = gl_LocalInvocationIndex, b = l >> 3u;
  uvec2 xy = gl_WorkGroupID.xy * 8u + uvec2((b & 3u) * 2u + (l & 1u), (b >> 2u) * 4u + ((l >> 1u) & 3u));
  if (xy.x >= rp.width || xy.y >= rp.height) return;
  pixel = xy.y * rp.width + xy.x;
  uint stored;
#if defined(STRATA_FLOOR_RESOLVE_COUNT) && defined(STRATA_SORT_NODES)
  // Measurement floor: the pixel's count (its node indices) only; shown as empty.
  uint n = fetchNodes(pixel, stored) & 0u;
  stored = n;
#elif defined(STRATA_FLOOR_RESOLVE_READ) && defined(STRATA_SORT_NODES)
  // Measurement floor: each fragment read once, in fetch order, no sort.
  uint n = fetchNodes(pixel, stored);
  for (uint i = 0u; i < n; ++i) sortKeys[i] = i;
  if (!kEffectReadsSorted)
    for (uint i = 0u; i < n; ++i) list[i] = loadNode(nodeOf(i));
#elif defined(STRATA_SORT_NODES)
  uint n = fetchNodes(pixel, stored);
  sortNodes(n, !kEffectReadsSorted);  // the capture's fragments sorted by key (sort.glsl)
#else
  uint n = fetchFragments(pixel, stored);
  sortFragments(n);
#endif
  if (stored > n) atomicAdd(stats.resolveOverflow, stored - n);
  vec4 c = effectOfSortedList(n, stored);
#if !defined(EFFECT_DIGEST)
  imageStore(outImage, ivec2(xy), c);
#endif
}
#endif
