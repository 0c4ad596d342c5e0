// The fragment payload every capture stores, and the order every method is checked by.
// uvec4: x = depth bits (floatBitsToUint of gl_FragCoord.z, monotonic for depths >= 0),
//        y = straight RGBA8 colour (packUnorm4x8), z = primitive id (unique in the frame,
//        never 0), w = meta: bit 0 front facing, bits 8.. object id.
// The reference order is (depth, primitive id): METHODS.md "Accuracy".
#ifndef STRATA_FRAGMENT_GLSL
#define STRATA_FRAGMENT_GLSL

#define Fragment uvec4
const uint kNoFragment = 0xffffffffu;

float fragmentDepth(Fragment f) { return uintBitsToFloat(f.x); }
vec4 fragmentColor(Fragment f) { return unpackUnorm4x8(f.y); }
uint fragmentPrimitive(Fragment f) { return f.z; }
bool fragmentFrontFacing(Fragment f) { return (f.w & 1u) != 0u; }
uint fragmentObject(Fragment f) { return f.w >> 8; }

// a before b in the reference order.
bool fragmentLess(Fragment a, Fragment b) { return a.x < b.x || (a.x == b.x && a.z < b.z); }

// Per-pixel digest of a sorted list (two FNV-1a style 32-bit hashes over depth bits and
// primitive ids); engine/passes/reference.cpp computes the same on the CPU.
uvec2 digestStep(uvec2 h, Fragment f) {
  h.x = (h.x ^ f.x) * 16777619u;
  h.x = (h.x ^ f.z) * 16777619u;
  h.y = (h.y ^ f.z) * 2246822519u;
  h.y = (h.y ^ f.x) * 3266489917u;
  h.y ^= h.y >> 15;
  return h;
}
const uvec2 kDigestSeed = uvec2(2166136261u, 374761393u);

#endif
