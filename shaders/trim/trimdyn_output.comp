#version 460
// Output of the dynamic-rule trim variants (passes/peel: trimdyn_f2b; thesis 8.1.2): the
// pick buffer (engine/scene/trim.h; the trimdyn resolve's flags, plus kTrimFlagUnresolved
// where --max-passes stopped the walk) and the image, drawn as the trimdyn resolve draws
// it; on a frame that starts a sequence, the new reference classes of every pixel into the
// dynamic trim state (Alg. 8.11 lines 2-5: once per reference frame; a pixel the walk did
// not finish keeps none, so the frames after it flag it).
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = kSetFrame, binding = kBindingResolveImage, rgba8) uniform writeonly image2D outImage;
layout(set = kSetFrame, binding = kBindingResolvePicks, std430) writeonly buffer Picks { uvec2 picks[]; };
layout(set = kSetFrame, binding = kBindingResolveTrimParams, std430) readonly buffer TrimParams { uint tp[]; };
layout(set = kSetFrame, binding = kBindingResolveDynState, std430) buffer DynState { uint ds[]; };
#define DYN_TP(i) tp[i]
#define DYN_DS(i) ds[i]
#include "trimdyn_peel_state.glsl"
layout(push_constant) uniform ResolveParams {
  vec4 background;
  uint width;
  uint height;
  uint layer;
  uint pad;
} rp;

void main() {
  uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= rp.width || xy.y >= rp.height) return;
  uint p = xy.y * rp.width + xy.x;
  const uint kind = tp[2], S = tp[12], P = tp[15];
  uint flags = TSTATE(p, D_FLAGS), pick = kTrimPickNone;
  bool done = TSTATE(p, T_DONE) != 0u;
  if (done) pick = TSTATE(p, T_PICK);
  else flags |= kTrimFlagUnresolved;  // still walking when the bound on passes stopped the loop
  if (kind != 1u)
    for (uint s = 0u; s < S; ++s) {
      DynWalk w = loadWalk(p, s);
      bool ok = done && TSTATE(p, D_TRUSTED) != 0u && !w.newOverflow;
      for (uint k = 0u; k < 4u; ++k) ds[4u * (s * P + p) + k] = ok ? w.newBits[k] : 0u;
      ds[4u * S * P + s * P + p] = ok ? w.nc : kDynInvalid;
    }
  picks[p] = uvec2(pick, flags);
  vec4 c = vec4(rp.background.rgb, 1.0);
  if ((flags & (kTrimFlagOverflow | kTrimFlagUnresolved)) != 0u) c = vec4(1.0, 0.0, 1.0, 1.0);
  else if ((flags & kTrimFlagViolation) != 0u) c = vec4(1.0, 1.0, 0.0, 1.0);
  else if (pick == kTrimPickCap) c = vec4(uintBitsToFloat(tp[8]), uintBitsToFloat(tp[9]), uintBitsToFloat(tp[10]), 1.0);
  else if (pick != kTrimPickNone) c = vec4(unpackUnorm4x8(TSTATE(p, T_COLOR)).rgb, 1.0);
  imageStore(outImage, ivec2(xy), c);
}
