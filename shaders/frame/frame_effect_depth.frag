#version 460
// The frame builder's effect pass (passes/frame), depth-aware: the objects that asked for the
// trim / CSG / collide effect are drawn again into the frame's colour and depth (the opaque
// objects' Z-buffer, or cleared ones), keeping at each pixel only what the effect shows
// there: the fragment of the picked primitive (its own depth), the cap (the clip plane's
// depth zc = a x' + b y' + c, thesis 8.1.2) or, where the effect flagged the pixel, its
// nearest fragment. The depth test (LESS, written) then hides an effect surface behind an
// opaque object and shows one in front, and the transparent capture that follows, tested
// against this depth, keeps only the transparent fragments in front of both.
#extension GL_GOOGLE_include_directive : require
#include "scene_draw.glsl"
#include "trim_rules.glsl"

layout(set = kSetFrameEffect, binding = kBindingFrameOther, rgba8) uniform readonly image2D effectImage;
layout(set = kSetFrameEffect, binding = kBindingFramePicks, std430) readonly buffer Picks { uvec2 picks[]; };

layout(constant_id = kSpecTrimClip) const uint kClipMode = 0u;  // 0: no plane (no cap)
layout(constant_id = kSpecClipA) const float kClipA = 0.0;
layout(constant_id = kSpecClipB) const float kClipB = 0.0;
layout(constant_id = kSpecClipC) const float kClipC = 0.0;

layout(location = 0) out vec4 outColor;

void main() {
  ivec2 xy = ivec2(gl_FragCoord.xy);
  uvec2 p = picks[uint(xy.y) * uint(frame.viewport.x) + uint(xy.x)];
  float z = gl_FragCoord.z;
  if (p.x == kTrimPickCap && kClipMode != 0u) {
    // The same sum, in the same order, as trim_effect.glsl's zc (precise: no contraction).
    precise float ax = kClipA * (float(xy.x) + 0.5);
    precise float by = kClipB * (float(xy.y) + 0.5);
    precise float sxy = ax + by;
    z = sxy + kClipC;
  } else if (p.x != framePrimitiveId(uint(gl_PrimitiveID)) &&
             (p.y & (kTrimFlagOverflow | kTrimFlagUnresolved)) == 0u) {
    discard;
  }
  gl_FragDepth = z;
  outColor = imageLoad(effectImage, xy);
}
