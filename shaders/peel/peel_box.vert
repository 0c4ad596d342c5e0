#version 460
// Geometry culling (thesis 6.4): an object's world-space bounding box, drawn in place of it.
#extension GL_GOOGLE_include_directive : require
#include "scene_draw.glsl"
layout(location = 0) in vec3 inPosition;
void main() { gl_Position = frame.viewProj * vec4(inPosition, 1.0); }
