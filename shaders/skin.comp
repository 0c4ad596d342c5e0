#version 460
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"  // binding and constant ids (shaders/abi/storage_abi.json)
// GPU skinning (thesis 2.3): skins a pose into the scene's interleaved vertex buffer
// (position + normal, 6 floats = 24 bytes per vertex, SceneGpu::kVertexStride).
// kModel 0: linear blend skinning, eq. 2.3/2.4 (blended 3x4 matrix T_j = sum_b w_bj M_b).
// kModel 1: dual quaternion skinning, eq. 2.5 (DLB: sign flip into slot 0's hemisphere for
//           antipodality, blend, divide by |real|). The float reference it must equal is
//           anim::skinPackedLbs / skinPackedDqs (engine/anim/SKINNING.md, "GPU layout").
// The source is the rest pose, or (params.fromRest == 0) this buffer's own previous contents:
// pose-to-pose playback, v^t = blend(Q^t) v^(t-1) (eq. 4.9 LBS, eq. 4.10-4.11 DQS). Each
// invocation reads and writes only its own vertex, so skinning in place is race free.
layout(local_size_x_id = kSpecWorkgroupSize) in;
layout(constant_id = kSpecModel) const uint kModel = 0u;

layout(set = kSetFrame, binding = kBindingSkinRest, std430) readonly buffer Rest { vec4 rest[]; };      // 2 per vertex: position (w 1), normal (w 0)
struct Influence {
  uvec4 bone;   // slot 0: the dominant influence
  vec4 weight;  // convex
};
layout(set = kSetFrame, binding = kBindingSkinInfluences, std430) readonly buffer Influences { Influence inf[]; };
layout(set = kSetFrame, binding = kBindingSkinBones, std430) readonly buffer Bones { vec4 bones[]; };    // LBS: 3 rows per bone; DQS: real, dual
layout(set = kSetFrame, binding = kBindingSkinParams) uniform Params {
  uint frame;     // which pose of the bone buffer
  uint fromRest;  // 1: skin the rest pose; 0: skin the output in place (pose-to-pose)
  uint pad0, pad1;
} params;
layout(set = kSetFrame, binding = kBindingSkinOut, std430) buffer Out { float outv[]; };  // 6 floats per vertex

layout(push_constant) uniform Push {
  uint vertexCount;
  uint boneCount;
  uint firstVertex;  // where the mesh's vertices start in the output buffer
} pc;

void main() {
  const uint v = gl_GlobalInvocationID.x;
  if (v >= pc.vertexCount) return;
  const uint o = 6u * (pc.firstVertex + v);
  vec3 x, n;
  if (params.fromRest != 0u) {
    x = rest[2u * v].xyz;
    n = rest[2u * v + 1u].xyz;
  } else {
    x = vec3(outv[o], outv[o + 1u], outv[o + 2u]);
    n = vec3(outv[o + 3u], outv[o + 4u], outv[o + 5u]);
  }
  const uvec4 b = inf[v].bone;
  const vec4 w = inf[v].weight;
  vec3 px, pn;
  if (kModel == 0u) {
    // Eq. 2.3: T_j = sum_b w_bj M_b, rows of [N | t]; x' = T_j [x; 1].
    const uint base = 3u * pc.boneCount * params.frame;
    vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
    for (uint s = 0u; s < 4u; ++s) {
      const uint m = base + 3u * b[s];
      r0 += w[s] * bones[m];
      r1 += w[s] * bones[m + 1u];
      r2 += w[s] * bones[m + 2u];
    }
    const vec4 xh = vec4(x, 1.0);
    px = vec3(dot(r0, xh), dot(r1, xh), dot(r2, xh));
    // Normal: the blended linear part N (the rotation part for rigid bones), renormalised.
    pn = vec3(dot(r0.xyz, n), dot(r1.xyz, n), dot(r2.xyz, n));
  } else {
    // Eq. 2.5 (DLB): q_j = sum_b w_bj sign_b q_b / |sum ...|, sign_b = sign(<q_b0, q_b>) with
    // b0 the bone of slot 0 (the dominant influence: packInfluences puts it there).
    const uint base = 2u * pc.boneCount * params.frame;
    const vec4 pivot = bones[base + 2u * b[0]];
    vec4 r = vec4(0.0), d = vec4(0.0);
    for (uint s = 0u; s < 4u; ++s) {
      const vec4 qr = bones[base + 2u * b[s]];
      const vec4 qd = bones[base + 2u * b[s] + 1u];
      const float ws = dot(pivot, qr) < 0.0 ? -w[s] : w[s];
      r += ws * qr;
      d += ws * qd;
    }
    const float len = length(r);
    r /= len;
    d /= len;
    // x' = x + 2 r.xyz x (r.xyz x x + r.w x) + 2 (r.w d.xyz - d.w r.xyz + r.xyz x d.xyz)
    px = x + 2.0 * cross(r.xyz, cross(r.xyz, x) + r.w * x) + 2.0 * (r.w * d.xyz - d.w * r.xyz + cross(r.xyz, d.xyz));
    pn = n + 2.0 * cross(r.xyz, cross(r.xyz, n) + r.w * n);  // rotation only
  }
  const float nl = length(pn);
  pn = nl > 0.0 ? pn / nl : pn;
  outv[o] = px.x;
  outv[o + 1u] = px.y;
  outv[o + 2u] = px.z;
  outv[o + 3u] = pn.x;
  outv[o + 4u] = pn.y;
  outv[o + 5u] = pn.z;
}
