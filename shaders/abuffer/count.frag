#version 460
// Count pass of PreCalc and the S-buffer (thesis 5.1.1): f(p) by a per-pixel atomic add.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"

void main() { atomicAdd(pixelWords[pixelIndex()], 1u); }
