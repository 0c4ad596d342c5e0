#version 460
// F2B depth peeling, one iteration (thesis 2.4.2): the depth test keeps the nearest fragment
// behind the layer peeled last at this pixel; its payload goes to an RGBA32UI target.
// Equal depths cannot be told apart: all but one of them are lost (what f2b gets wrong).
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"

layout(location = 0) out uvec4 outFragment;

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  // pixelWords: layers peeled so far; linkWords: the depth bits of the last one.
  if (pixelWords[p] > 0u && f.x <= linkWords[p]) discard;
  outFragment = f;
}
