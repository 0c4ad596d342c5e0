#version 460
// The per-pixel steps of the trim variants (passes/peel: trim_f2b, trim_dual, trim_2pass;
// thesis 8.1.2), one STEP_* define each, dispatched by the peeling node after each pass.
//
// What a pixel computes (the CPU reference: passes/peel/trim_peel.h):
//   trim (Table 8.3): the first layer behind the clip depth d0 whose two sides classify
//     differently under the static rule (w in front of it vs. w behind it); with capping,
//     the plane itself where w(d0) is interior;
//   classification only (Table 8.2, and trim_2pass always): the plane where w(d0) is
//     interior and capping is on, else the nearest layer behind d0 (clipping + capping of
//     the classified solid, no walk to a boundary).
// The shown fragment of a layer is its smallest primitive id.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "trim_peel_state.glsl"
layout(push_constant) uniform Params { uint width, height, iteration, maxIterations; } params;

// The front end's layer F with w in front of it: decides the cap when F is the first layer
// behind d0, and whether F is the answer. Returns true when the pixel is done; else writes
// w behind F.
bool frontLayer(uint p, uint F) {
  int w = tInt(p, T_WF), d = int(TSTATE(p, T_FF)) - int(TSTATE(p, T_FB));
  if (behindClip(p, F)) {
    if (TSTATE(p, T_CROSSED) == 0u) {
      TSTATE(p, T_CROSSED) = 1u;
      // w in front of the first layer behind d0 is w(d0): capping shows the plane there.
      if (kTrimCap != 0u && inside(w)) {
        trimFinish(p, kTrimPickCap, 0u);
        return true;
      }
    }
    if (kTrimClassify != 0u || inside(w) != inside(w + d)) {
      trimFinish(p, TSTATE(p, T_FID), F);
      return true;
    }
  }
  TSTATE(p, T_WF) = uint(w + d);
  return false;
}

// Every layer has been counted (or the back end passed d0) and the front found no answer:
// the nearest change the back end found, or the plane where w(d0) is interior.
void finishFromBack(uint p, int wAtClip) {
  uint pick = TSTATE(p, T_CAND), z = TSTATE(p, T_CANDZ);
  if (kTrimCap != 0u && TSTATE(p, T_CROSSED) == 0u && inside(wAtClip)) {
    pick = kTrimPickCap;
    z = 0u;
  }
  trimFinish(p, pick, z);
}

void clearLayerWords(uint p) {
  TSTATE(p, T_FF) = 0u;
  TSTATE(p, T_FB) = 0u;
  TSTATE(p, T_FID) = kNone;
  TSTATE(p, T_BF) = 0u;
  TSTATE(p, T_BB) = 0u;
  TSTATE(p, T_BID) = kNone;
  TSTATE(p, T_NEXTF) = kNone;
  TSTATE(p, T_NEXTB) = 0u;
}

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
#if defined(STEP_TRIM_RESET)
  for (uint w = 0u; w < kStateWords; ++w) TSTATE(p, w) = 0u;
  TSTATE(p, T_F) = kNone;
  clearLayerWords(p);
  TSTATE(p, T_CLIP) = floatBitsToUint(clipDepthAt(p % params.width, p / params.width, params.width, params.height));
  return;
#elif defined(STEP_TRIM_INIT)
  // After the initial pass: pixels with a fragment start; DUAL's back end starts behind the
  // last layer with the pixel's whole signed count.
  TSTATE(p, T_WB) = uint(int(TSTATE(p, T_TF)) - int(TSTATE(p, T_TB)));
  more = TSTATE(p, T_F) != kNone;
#elif defined(STEP_TRIM_F2B)
  // Multi-pass F2B trim (8.1.2): one layer per iteration, front to back.
  uint F = TSTATE(p, T_F);
  if (F != kNone) {
    worked = true;
    if (!frontLayer(p, F)) {
      uint next = TSTATE(p, T_NEXTF);
      if (next == kNone) finishFromBack(p, tInt(p, T_WF));  // ran out of layers (nothing from the back)
      else {
        TSTATE(p, T_F) = next;
        more = true;
      }
    }
    clearLayerWords(p);
  }
#elif defined(STEP_TRIM_DUAL)
  // Dual-peeling trim (8.1.2): a front layer and a back layer per iteration. The back end
  // walks from the far end with the exact w behind it (the pixel's whole count), keeps the
  // nearest classification change it saw, and ends the pixel when it passes d0 (every layer
  // behind d0 counted: the change nearest to d0 is the answer, w behind it is w(d0)).
  uint F = TSTATE(p, T_F);
  if (F != kNone) {
    worked = true;
    uint B = TSTATE(p, T_B);
    bool done = frontLayer(p, F);
    if (!done && B > F) {
      int wb = tInt(p, T_WB), wbBefore = wb - (int(TSTATE(p, T_BF)) - int(TSTATE(p, T_BB)));
      if (behindClip(p, B)) {
        if (kTrimClassify != 0u || inside(wbBefore) != inside(wb)) {
          TSTATE(p, T_CAND) = TSTATE(p, T_BID);
          TSTATE(p, T_CANDZ) = B;
        }
        TSTATE(p, T_WB) = uint(wbBefore);
      } else {
        finishFromBack(p, wb);
        done = true;
      }
    }
    if (!done) {
      uint nextF = TSTATE(p, T_NEXTF);
      if (nextF == kNone) {
        finishFromBack(p, tInt(p, T_WF));  // the two ends met
      } else {
        TSTATE(p, T_F) = nextF;
        TSTATE(p, T_B) = TSTATE(p, T_NEXTB);  // = nextF: one layer left, the back end rests
        more = true;
      }
    }
    clearLayerWords(p);
  }
#elif defined(STEP_TRIM_CLASSIFY)
  // trim_2pass, after Alg. 8.9: p.class = static_rule(p.index). Interior with capping: the
  // plane; no fragment behind d0: nothing; else pass 2 finds the closest one.
  TSTATE(p, T_WB) = uint(int(TSTATE(p, T_TF)) - int(TSTATE(p, T_TB)));
  int w = int(TSTATE(p, T_FF)) - int(TSTATE(p, T_FB));
  TSTATE(p, T_WF) = uint(w);
  if (kTrimCap != 0u && inside(w)) trimFinish(p, kTrimPickCap, 0u);
  else if (TSTATE(p, T_F) == kNone) trimFinish(p, kTrimPickNone, 0u);
  else more = true;
#elif defined(STEP_TRIM_CLOSEST)
  // trim_2pass, after Alg. 8.10: the closest fragment behind d0 is shown.
  uint F = TSTATE(p, T_F);
  if (TSTATE(p, T_DONE) == 0u && F != kNone) {
    worked = true;
    trimFinish(p, TSTATE(p, T_FID), F);
  }
#else
#error "no STEP_ selected"
#endif
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
