#version 460
// The depth an F2B iteration after the first starts from, per pixel, drawn inside its
// geometry pass before the scene (passes/peel/peel_loop.cpp; depth test ALWAYS, written, no
// colour): 1.0 where the pixel still peels, so the LESS test keeps the nearest fragment
// behind the last layer, and 0.0 where the last iteration found nothing behind the last
// layer (peel_step_f2b.comp wrote 1.0's bits), so the early depth test rejects every
// fragment of a finished pixel before peel_f2b.frag runs (on llvmpipe the shader's own test
// is a masked discard that still runs the whole shader).
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"

layout(set = kSetPeelLast, binding = kBindingPeelLastImage, r32ui) uniform readonly uimage2D lastLayer;

void main() {
  bool finished = imageLoad(lastLayer, ivec2(gl_FragCoord.xy)).x == floatBitsToUint(1.0);
  gl_FragDepth = finished ? 0.0 : 1.0;
}
