// Frame and per-draw data shared by every geometry pass. Set 0: the frame's uniforms and
// an array of per-draw records; a push constant selects the draw. Primitive ids are
// gl_PrimitiveID + 1 offset by the triangles of the earlier draws, so they are unique in the
// frame and never 0 (0 means "no fragment") — METHODS.md.
#ifndef STRATA_SCENE_DRAW_GLSL
#define STRATA_SCENE_DRAW_GLSL
#include "strata_abi.glsl"

layout(set = kSetFrame, binding = kBindingFrameUniforms, std140) uniform FrameUniforms {
  mat4 viewProj;
  vec4 eye;       // xyz: camera position
  vec4 viewport;  // width, height, 1/width, 1/height
} frame;

struct DrawRecord {
  mat4 model;
  mat4 normalMatrix;  // inverse transpose of model's upper 3x3, in a mat4
  vec4 color;         // rgb, alpha
  uvec4 ids;          // x: primitive base, y: object id, z, w: unused
};

layout(set = kSetFrame, binding = kBindingDrawRecords, std430) readonly buffer DrawRecords { DrawRecord draws[]; };

layout(push_constant) uniform DrawConstants { uint drawIndex; } pc;

uint framePrimitiveId(uint localPrimitiveId) { return draws[pc.drawIndex].ids.x + localPrimitiveId + 1u; }

#endif
