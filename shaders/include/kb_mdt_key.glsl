#ifndef STRATA_KB_MDT_KEY_GLSL
#define STRATA_KB_MDT_KEY_GLSL
#include "fragment.glsl"
// 24-bit depth, 8 low bits of the primitive id: KB-MDT's 32-bit packed key.
uint mdtKey(Fragment f) {
  uint d = uint(clamp(fragmentDepth(f), 0.0, 1.0) * 16777215.0);
  return (d << 8) | (fragmentPrimitive(f) & 0xffu);
}
#endif
