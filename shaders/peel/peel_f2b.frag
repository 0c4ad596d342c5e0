#version 460
// Geometry pass `peel_f2b` of the peeling family (passes/peel/peel_table.cpp lists which
// variants draw it; shaders/include/peel_state.glsl documents the state words). Vertex
// shader: scene_flat.vert (the draw's colour and ids as flat inputs).
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"

#ifndef PEEL_FIRST_LAYER
// The last finished layer's depth bits per pixel (R32UI), written by peel_step_f2b.comp:
// 1.0's bits where the last iteration found nothing behind it.
layout(set = kSetPeelLast, binding = kBindingPeelLastImage, r32ui) uniform readonly uimage2D lastLayer;
#endif
// PEEL_FIRST_LAYER (peel_f2b_first.frag, shaders/CMakeLists.txt): the first iteration, nothing
// peeled yet: no test, no discard, so the depth test runs before the shader (early-z) as in
// the Z-buffer pass.

layout(location = 2) flat in vec4 vColor;
layout(location = 3) flat in uvec2 vIds;
layout(location = 0) out uvec4 outFragment;

void main() {
  // F2B (2.4.2): the depth test (LESS) keeps the nearest fragment behind the last layer; the
  // fragments at or in front of it are dropped first, before any shading (the discard keeps
  // the depth write late: every fragment that passes the depth test runs this test).
#ifndef PEEL_FIRST_LAYER
  if (floatBitsToUint(gl_FragCoord.z) <= imageLoad(lastLayer, ivec2(gl_FragCoord.xy)).x) discard;
#endif
  // makeFragment() (capture_frag.glsl) with the draw's words from the flat inputs.
#if defined(STRATA_FLOOR_PEEL_TEST)
  // Measurement floor (docs/PERFORMANCE.md): the test, the discard, the late depth test and
  // the 16-byte output, without the shading (the colour is the draw's: the image is wrong,
  // the layers' depths and ids, and so the iterations, are the method's).
  vec3 c = vColor.rgb;
#else
  vec3 c = headlight(vColor.rgb, vNormal, vWorld, frame.eye.xyz, 0.25);
#endif
  outFragment = uvec4(floatBitsToUint(gl_FragCoord.z), packUnorm4x8(vec4(c, vColor.a)), vIds.x + uint(gl_PrimitiveID) + 1u,
                      (gl_FrontFacing ? 1u : 0u) | (vIds.y << 8));
}
