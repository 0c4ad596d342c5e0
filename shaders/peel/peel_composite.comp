#version 460
// Composite mode of the peeling methods (--peel-composite): the frame from the layers
// composited pass by pass, front "under" accumulation C, T and back "over" accumulation Cb,
// Tb (peel_step.glsl): C + T (Cb + Tb background). Nothing else is kept.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
#include "peel_state.glsl"
layout(set = kSetFrame, binding = kBindingResolveImage, rgba8) uniform writeonly image2D outImage;
layout(push_constant) uniform ResolveParams {
  vec4 background;
  uint width;
  uint height;
  uint layer;
  uint pad;
} rp;
float accum(uint p, uint w) { return uintBitsToFloat(lockWords[accumWord(p, w)]); }
void main() {
  uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= rp.width || xy.y >= rp.height) return;
  uint p = xy.y * rp.width + xy.x;
  vec3 c = vec3(accum(p, 0u), accum(p, 1u), accum(p, 2u));
  vec3 cb = vec3(accum(p, 4u), accum(p, 5u), accum(p, 6u));
  vec3 rgb = c + accum(p, 3u) * (cb + accum(p, 7u) * rp.background.rgb);
  imageStore(outImage, ivec2(xy), vec4(rgb, 1.0));
}
