// Effects (resolve side of ARCHITECTURE.md): each consumes the depth-sorted local list[0..n)
// of one pixel. `stored` is the capture's count for the pixel (for the heat map).
#ifndef STRATA_EFFECTS_GLSL
#define STRATA_EFFECTS_GLSL
#include "fragment.glsl"

// One fragment of the front-to-back "under" compositing (thesis 5.1.3): its straight RGBA8
// colour word adds T a c to C, and T becomes T (1 - a). OIT and OVER walk the sorted list
// with it (and the subgroup resolve variant, resolve_subgroup.glsl).
void compositeStep(inout vec3 c, inout float t, uint colourWord) {
  vec4 f = unpackUnorm4x8(colourWord);
  c += t * f.a * f.rgb;
  t *= 1.0 - f.a;
}

#if defined(EFFECT_OIT)
// Order-independent transparency (thesis 5.1.3, 7.2): front-to-back "under" compositing of
// premultiplied colours, C = sum_i T_i a_i c_i with T_0 = 1, T_{i+1} = T_i (1 - a_i), then the
// background through what is left: C + T_n * background.
vec4 applyEffect(uint n, uint stored) {
  vec3 c = vec3(0.0);
  float t = 1.0;
  for (uint i = 0u; i < n; ++i) compositeStep(c, t, SORTED_COLOR(i));
  return vec4(c + t * rp.background.rgb, 1.0);
}
#elif defined(EFFECT_OVER)
// The same compositing kept premultiplied for a later "over" (the frame builder's
// transparent objects over the opaque ones, passes/frame): rgb = C, a = 1 - T_n, so the
// frame is C + T_n * opaque without the background.
vec4 applyEffect(uint n, uint stored) {
  vec3 c = vec3(0.0);
  float t = 1.0;
  for (uint i = 0u; i < n; ++i) compositeStep(c, t, SORTED_COLOR(i));
  return vec4(c, 1.0 - t);
}
#elif defined(EFFECT_LAYER)
// The n-th layer view (thesis 2.4.2): the colour of layer rp.layer (0 = nearest), opaque.
vec4 applyEffect(uint n, uint stored) {
  return rp.layer < n ? vec4(fragmentColor(list[rp.layer]).rgb, 1.0) : vec4(rp.background.rgb, 1.0);
}
#elif defined(EFFECT_HEAT)
// Depth complexity heat map: black for empty pixels, then blue -> green -> red as the count
// approaches rp.layer (the scale's maximum).
vec4 applyEffect(uint n, uint stored) {
  if (stored == 0u) return vec4(0.0, 0.0, 0.0, 1.0);
  float x = clamp(float(stored) / float(max(rp.layer, 1u)), 0.0, 1.0);
  vec3 c = x < 0.5 ? mix(vec3(0.0, 0.2, 1.0), vec3(0.0, 1.0, 0.2), x * 2.0) : mix(vec3(0.0, 1.0, 0.2), vec3(1.0, 0.1, 0.0), x * 2.0 - 1.0);
  return vec4(c, 1.0);
}
#elif defined(EFFECT_COPLANAR)
// Coplanarity detector (thesis 6.5, Fig. 6.9): the pixel's coplanar fragment count, the
// fragments of the sorted list that share their exact depth bits with a neighbour (so with
// another fragment of the pixel), as a palette colour: gray = none, red = 2, blue = 3,
// green = 4, cyan = 5, aquamarine = 6, fuchsia = 7, yellow = 8, brown = 9 and more; the
// background where the pixel is empty. passes/reference (coplanarCount, coplanarPalette)
// computes the same on the CPU.
uint coplanarCount(uint n) {
  uint c = 0u;
  for (uint i = 0u; i < n; ++i) {
    bool tie = (i > 0u && list[i - 1u].x == list[i].x) || (i + 1u < n && list[i + 1u].x == list[i].x);
    if (tie) ++c;
  }
  return c;
}
vec4 applyEffect(uint n, uint stored) {
  if (n == 0u) return vec4(rp.background.rgb, 1.0);
  const uvec3 palette[10] = uvec3[10](uvec3(128u, 128u, 128u), uvec3(128u, 128u, 128u), uvec3(255u, 0u, 0u),
                                       uvec3(0u, 0u, 255u), uvec3(0u, 255u, 0u), uvec3(0u, 255u, 255u),
                                       uvec3(127u, 255u, 212u), uvec3(255u, 0u, 255u), uvec3(255u, 255u, 0u),
                                       uvec3(165u, 42u, 42u));
  return vec4(vec3(palette[min(coplanarCount(n), 9u)]) / 255.0, 1.0);
}
#elif defined(EFFECT_TRIM_FAMILY)
// Trim, CSG, collide: applyEffect is in trim_effect.glsl, included below.
#elif defined(EFFECT_DIGEST)
// Not an image: the per-pixel digest of the sorted list, for the accuracy columns.
vec4 applyEffect(uint n, uint stored) {
  uvec2 h = kDigestSeed;
  for (uint i = 0u; i < n; ++i) {
    uvec2 o = SORTED_ORDER(i);
    h = digestStep(h, Fragment(o.x, 0u, o.y, 0u));
  }
  digests[pixel] = uvec4(h, n, stored);
  return vec4(0.0);
}
#else
#error "no effect selected"
#endif
#if defined(EFFECT_TRIMDYN)
#include "trim_dynamic.glsl"
#elif defined(EFFECT_TRIM_FAMILY)
#include "trim_effect.glsl"
#endif
#endif
