#version 460
// Geometry pass shared by the methods that draw the scene: model and view-projection
// transforms, world-space position and normal for shading.
#extension GL_GOOGLE_include_directive : require
#include "scene_draw.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 0) out vec3 vNormal;
layout(location = 1) out vec3 vWorld;

void main() {
  DrawRecord d = draws[pc.drawIndex];
  vec4 world = d.model * vec4(inPosition, 1.0);
  vWorld = world.xyz;
  vNormal = mat3(d.normalMatrix) * inNormal;
  gl_Position = frame.viewProj * world;
}
