#version 460
// Vertex shader of the Z-buffer pass (zbuffer.frag) and of the F2B geometry pass
// (peel/peel_f2b.frag): zbuffer.vert's transforms plus the draw's colour and ids as flat
// outputs. On lavapipe a fragment shader's storage-buffer read runs a per-lane loop even for
// a uniform index (draws[pc.drawIndex]), so the per-draw words are read here, once per
// vertex, instead of once per fragment (issue 17); both passes read them the same way, so
// their times compare like with like.
#extension GL_GOOGLE_include_directive : require
#include "scene_draw.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 0) out vec3 vNormal;
layout(location = 1) out vec3 vWorld;
layout(location = 2) flat out vec4 vColor;  // DrawRecord::color
layout(location = 3) flat out uvec2 vIds;   // DrawRecord::ids.xy: primitive base, object id

void main() {
  DrawRecord d = draws[pc.drawIndex];
  vec4 world = d.model * vec4(inPosition, 1.0);
  vWorld = world.xyz;
  vNormal = mat3(d.normalMatrix) * inNormal;
  vColor = d.color;
  vIds = d.ids.xy;
  gl_Position = frame.viewProj * world;
}
