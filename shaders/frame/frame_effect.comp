#version 460
// The frame builder's effect overlay (passes/frame): where the trim / CSG / collide effect of
// the objects that asked for it shows something (a fragment, the cap, or a pixel it flagged),
// the effect's image replaces the frame's; elsewhere the frame of the other objects stays.
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
#include "trim_rules.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = kSetFrame, binding = kBindingFrameImage, rgba8) uniform image2D frameImage;
layout(set = kSetFrame, binding = kBindingFrameOther, rgba8) uniform readonly image2D effectImage;
layout(set = kSetFrame, binding = kBindingFramePicks, std430) readonly buffer Picks { uvec2 picks[]; };
layout(push_constant) uniform Push { uvec2 size; } pc;

void main() {
  uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= pc.size.x || xy.y >= pc.size.y) return;
  uvec2 p = picks[xy.y * pc.size.x + xy.x];
  if (p.x != kTrimPickNone || (p.y & (kTrimFlagOverflow | kTrimFlagUnresolved)) != 0u) imageStore(frameImage, ivec2(xy), imageLoad(effectImage, ivec2(xy)));
}
