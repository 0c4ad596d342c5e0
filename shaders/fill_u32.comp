#version 460
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"  // binding and constant ids (shaders/abi/storage_abi.json)
// Fills a uint buffer with a value: clears counters and heads before capture passes.
// The workgroup size and the default value are specialization constants.
layout(local_size_x_id = kSpecWorkgroupSize) in;
layout(constant_id = kSpecDefaultValue) const uint kDefaultValue = 0u;

layout(set = kSetFrame, binding = kBindingFillTarget, std430) writeonly buffer Target { uint words[]; };
layout(push_constant) uniform Params {
  uint count;
  uint useDefault;  // 1: write kDefaultValue, 0: write value
  uint value;
} params;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < params.count) words[i] = params.useDefault != 0u ? kDefaultValue : params.value;
}
