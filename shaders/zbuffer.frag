#version 460
// Z-buffer (thesis 2.4): the nearest fragment of each pixel, opaque, by the depth test.
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"  // binding and constant ids (shaders/abi/storage_abi.json)
#include "scene_draw.glsl"
#include "shading.glsl"

layout(location = 0) in vec3 vNormal;
layout(location = 1) in vec3 vWorld;
layout(location = 2) flat in vec4 vColor;  // the draw's colour (scene_flat.vert)
layout(location = 0) out vec4 outColor;

layout(constant_id = kSpecAmbient) const float kAmbient = 0.25;

void main() {
  outColor = vec4(headlight(vColor.rgb, vNormal, vWorld, frame.eye.xyz, kAmbient), 1.0);
}
