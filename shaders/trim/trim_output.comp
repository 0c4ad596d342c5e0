#version 460
// Output of the trim variants that are their own pass nodes (passes/peel): the per-pixel
// pick buffer every trim variant writes (trim_rules.glsl: x = primitive id shown,
// kTrimPickNone, kTrimPickCap; y = flags) and the image: the shown fragment's colour
// (opaque), the cap colour where the plane is shown, the background elsewhere.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
#include "trim_peel_state.glsl"
layout(set = kSetFrame, binding = kBindingResolveImage, rgba8) uniform writeonly image2D outImage;
layout(set = kSetFrame, binding = kBindingResolvePicks, std430) writeonly buffer Picks { uvec2 picks[]; };
layout(push_constant) uniform ResolveParams {
  vec4 background;
  uint width;
  uint height;
  uint layer;
  uint pad;
} rp;
const vec4 kCapColor = vec4(0.95, 0.75, 0.25, 1.0);  // passes/trim/trim_setup.h capColor
void main() {
  uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= rp.width || xy.y >= rp.height) return;
  uint p = xy.y * rp.width + xy.x;
  uint flags = TSTATE(p, T_TF) != TSTATE(p, T_TB) ? kTrimFlagOpen : 0u;
  uint pick = kTrimPickNone;
  vec4 c = vec4(rp.background.rgb, 1.0);
  if (TSTATE(p, T_DONE) != 0u) {
    pick = TSTATE(p, T_PICK);
    if (pick == kTrimPickCap) c = kCapColor;
    else if (pick != kTrimPickNone) c = vec4(unpackUnorm4x8(TSTATE(p, T_COLOR)).rgb, 1.0);
  } else if (TSTATE(p, T_F) != kNone) {
    flags |= kTrimFlagUnresolved;  // still walking when the bound on passes stopped the loop
  }
  picks[p] = uvec2(pick, flags);
  imageStore(outImage, ivec2(xy), c);
}
