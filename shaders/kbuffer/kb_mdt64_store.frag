#version 460
// KB-MDT with 64-bit atomics (METHODS.md kb_mdt64, the variant the thesis could not run):
// one pass; the key is depth bits : RGBA8 colour in 64 bits, kept sorted in k slots by a
// cascade of atomicMin. No primitive id fits, so equal depths are ordered by colour.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#include "capture_frag.glsl"
#include "capture_stats.glsl"
layout(set = kSetCapture, binding = kBindingKeys64, std430) buffer Keys64 { uint64_t keys64[]; };
layout(constant_id = kSpecK) const uint kK = 8u;

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint64_t key = (uint64_t(f.x) << 32) | uint64_t(f.y);
  for (uint i = 0u; i < kK; ++i) {
    uint64_t old = atomicMin(keys64[p * kK + i], key);
    if (old == 0xffffffffffffffffUL) break;
    key = max(old, key);
  }
}
