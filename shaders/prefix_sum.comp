#version 460
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"  // binding and constant ids (shaders/abi/storage_abi.json)
// Exclusive prefix sum of n uints in three dispatches (PreCalc's memory offsets over every
// pixel, empty ones too): kPhase 0 scans blocks of 1024 in shared memory and writes the
// block totals, 1 scans the block totals in one workgroup (bounded loop over chunks),
// 2 adds each block's base.
layout(local_size_x = 256) in;
layout(constant_id = kSpecPhase) const uint kPhase = 0u;

layout(set = kSetFrame, binding = kBindingPrefixInput, std430) readonly buffer Input { uint inputs[]; };
layout(set = kSetFrame, binding = kBindingPrefixOutput, std430) buffer Output { uint outputs[]; };
layout(set = kSetFrame, binding = kBindingPrefixBlocks, std430) buffer Blocks { uint blocks[]; };
layout(push_constant) uniform Params { uint n; uint blockCount; } params;

#if defined(SUBGROUP_SCAN)
// prefix_sum_subgroup.comp (ab_prefix.cpp picks it where compute shaders have subgroup
// arithmetic): the workgroup scan from subgroup scans, two barriers instead of the
// Hillis-Steele scan's 17 (issue 17: on lavapipe a barrier switches all 32 of the
// workgroup's 8-lane batches: 7.7 -> 3.2 ms for 786 k counts with two).
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
shared uint subgroupBase[256];
shared uint groupTotal;

// The exclusive scan of the 256 threads' sums: the thread's base, and the workgroup's total.
uint scanThreadSums(uint sum, out uint total) {
  // Within the subgroup, then the subgroups' sums scanned by subgroup 0 (in chunks of its
  // size: any subgroup size, full or not).
  uint inclusive = subgroupInclusiveAdd(sum);
  uint subgroupSum = subgroupAdd(sum);
  if (subgroupElect()) subgroupBase[gl_SubgroupID] = subgroupSum;
  barrier();
  if (gl_SubgroupID == 0u) {
    uint lanes = subgroupAdd(1u), rank = subgroupExclusiveAdd(1u), carry = 0u;
    for (uint c = 0u; c < gl_NumSubgroups; c += lanes) {
      uint i = c + rank;
      uint x = i < gl_NumSubgroups ? subgroupBase[i] : 0u;
      uint before = subgroupExclusiveAdd(x);
      if (i < gl_NumSubgroups) subgroupBase[i] = carry + before;
      carry += subgroupAdd(x);
    }
    if (subgroupElect()) groupTotal = carry;
  }
  barrier();
  total = groupTotal;
  return subgroupBase[gl_SubgroupID] + inclusive - sum;
}
#else
shared uint partial[256];

// The exclusive scan of the 256 threads' sums: the thread's base, and the workgroup's total.
uint scanThreadSums(uint sum, out uint total) {
  uint t = gl_LocalInvocationID.x;
  partial[t] = sum;
  barrier();
  // Hillis-Steele inclusive scan over the 256 thread sums (8 steps).
  for (uint offset = 1u; offset < 256u; offset <<= 1u) {
    uint add = t >= offset ? partial[t - offset] : 0u;
    barrier();
    partial[t] += add;
    barrier();
  }
  total = partial[255];
  return partial[t] - sum;
}
#endif

// Scans 4 consecutive values per thread; returns the thread's exclusive base and the total.
uint scanWorkgroup(inout uint v[4], out uint total) {
  uint sum = 0u;
  for (int k = 0; k < 4; ++k) {
    uint x = v[k];
    v[k] = sum;
    sum += x;
  }
  return scanThreadSums(sum, total);
}

void main() {
  uint t = gl_LocalInvocationID.x;
  if (kPhase == 0u) {
    uint base = gl_WorkGroupID.x * 1024u + t * 4u;
    uint v[4];
    for (int k = 0; k < 4; ++k) v[k] = base + uint(k) < params.n ? inputs[base + uint(k)] : 0u;
    uint total;
    uint threadBase = scanWorkgroup(v, total);
    for (int k = 0; k < 4; ++k)
      if (base + uint(k) < params.n) outputs[base + uint(k)] = threadBase + v[k];
    if (t == 0u) blocks[gl_WorkGroupID.x] = total;
  } else if (kPhase == 1u) {
    uint carry = 0u;
    uint chunks = (params.blockCount + 1023u) / 1024u;
    for (uint c = 0u; c < chunks; ++c) {
      uint base = c * 1024u + t * 4u;
      uint v[4];
      for (int k = 0; k < 4; ++k) v[k] = base + uint(k) < params.blockCount ? blocks[base + uint(k)] : 0u;
      uint total;
      uint threadBase = scanWorkgroup(v, total);
      barrier();
      for (int k = 0; k < 4; ++k)
        if (base + uint(k) < params.blockCount) blocks[base + uint(k)] = carry + threadBase + v[k];
      carry += total;
      barrier();
    }
    if (t == 0u) blocks[params.blockCount] = carry;  // the grand total
  } else {
    uint base = gl_WorkGroupID.x * 1024u + t * 4u;
    uint add = blocks[gl_WorkGroupID.x];
    for (int k = 0; k < 4; ++k)
      if (base + uint(k) < params.n) outputs[base + uint(k)] += add;
  }
}
