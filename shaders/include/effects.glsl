// Effects (resolve side of ARCHITECTURE.md): each consumes the depth-sorted local list[0..n)
// of one pixel. `stored` is the capture's count for the pixel (for the heat map).
#ifndef STRATA_EFFECTS_GLSL
#define STRATA_EFFECTS_GLSL
#include "fragment.glsl"

#if defined(EFFECT_OIT)
// Order-independent transparency (thesis 5.1.3, 7.2): front-to-back "under" compositing of
// premultiplied colours, C = sum_i T_i a_i c_i with T_0 = 1, T_{i+1} = T_i (1 - a_i), then the
// background through what is left: C + T_n * background.
vec4 applyEffect(uint n, uint stored) {
  vec3 c = vec3(0.0);
  float t = 1.0;
  for (uint i = 0u; i < n; ++i) {
    vec4 f = fragmentColor(list[i]);
    c += t * f.a * f.rgb;
    t *= 1.0 - f.a;
  }
  return vec4(c + t * rp.background.rgb, 1.0);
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
#elif defined(EFFECT_DIGEST)
// Not an image: the per-pixel digest of the sorted list, for the accuracy columns.
vec4 applyEffect(uint n, uint stored) {
  uvec2 h = kDigestSeed;
  for (uint i = 0u; i < n; ++i) h = digestStep(h, list[i]);
  digests[pixel] = uvec4(h, n, stored);
  return vec4(0.0);
}
#else
#error "no effect selected"
#endif
#endif
