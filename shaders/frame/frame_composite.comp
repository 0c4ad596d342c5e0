#version 460
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
// The frame builder's composite (passes/frame): the transparent objects' capture, resolved
// premultiplied (effect "over": rgb = C, a = 1 - T), over the opaque objects' Z-buffer image,
// in place: frame = C + T * opaque (front-to-back "under" compositing, thesis 5.1.3).
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = kSetFrame, binding = kBindingFrameImage, rgba8) uniform image2D frameImage;
layout(set = kSetFrame, binding = kBindingFrameOther, rgba8) uniform readonly image2D overImage;
layout(push_constant) uniform Push { uvec2 size; } pc;

void main() {
  uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= pc.size.x || xy.y >= pc.size.y) return;
  vec4 o = imageLoad(frameImage, ivec2(xy));
  vec4 t = imageLoad(overImage, ivec2(xy));
  imageStore(frameImage, ivec2(xy), vec4(t.rgb + (1.0 - t.a) * o.rgb, 1.0));
}
