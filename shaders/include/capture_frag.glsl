// Shared by the fragment shaders of every capture pass: the fragment of this invocation as
// the payload of fragment.glsl, and its pixel's linear index.
#ifndef STRATA_CAPTURE_FRAG_GLSL
#define STRATA_CAPTURE_FRAG_GLSL

#include "scene_draw.glsl"
#include "shading.glsl"
#include "fragment.glsl"

layout(location = 0) in vec3 vNormal;
layout(location = 1) in vec3 vWorld;

Fragment makeFragment() {
  DrawRecord d = draws[pc.drawIndex];
  vec3 c = headlight(d.color.rgb, vNormal, vWorld, frame.eye.xyz, 0.25);
  return uvec4(floatBitsToUint(gl_FragCoord.z), packUnorm4x8(vec4(c, d.color.a)), framePrimitiveId(uint(gl_PrimitiveID)),
               (gl_FrontFacing ? 1u : 0u) | (d.ids.y << 8));
}

uint pixelIndex() { return uint(gl_FragCoord.y) * uint(frame.viewport.x) + uint(gl_FragCoord.x); }

#endif
