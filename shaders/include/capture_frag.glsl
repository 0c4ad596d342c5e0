// Shared by the fragment shaders of every capture pass: the fragment of this invocation as
// the payload of fragment.glsl, and its pixel's linear index.
#ifndef STRATA_CAPTURE_FRAG_GLSL
#define STRATA_CAPTURE_FRAG_GLSL

#include "scene_draw.glsl"
#include "shading.glsl"
#include "fragment.glsl"

// Depth and stencil tests before the shader runs, so a capture pass drawn against a depth
// attachment (the frame builder's transparent objects tested against the opaque depth,
// passes/frame) never stores a fragment the test rejects; without a depth attachment
// nothing is tested and nothing changes. Passes that discard before a depth write (the
// peeling family's) define STRATA_LATE_FRAGMENT_TESTS and declare their own.
#ifndef STRATA_LATE_FRAGMENT_TESTS
layout(early_fragment_tests) in;
#endif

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
