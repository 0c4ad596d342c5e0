// What every per-pixel step of the peeling family (passes/peel) shares: after each iteration
// a step keeps the fragments the iteration extracted (appending them to the pixel's list),
// moves the pixel to its next layer or identifier window, resets the iteration's words, and
// counts the pixels left to peel into the next iteration's predicate word: conditional
// rendering skips the iterations after the last one on the GPU, without a CPU round trip
// (thesis 6.4). One compute shader per step (shaders/peel/peel_step_*.comp).
#ifndef STRATA_PEEL_STEP_COMMON_GLSL
#define STRATA_PEEL_STEP_COMMON_GLSL
layout(local_size_x = 64) in;
#include "peel_state.glsl"
layout(push_constant) uniform Params { uint width, height, iteration, maxIterations; } params;

// What this iteration extracted at pixel p: appended to the kept list, or (composite mode)
// gathered here, sorted by (depth, primitive id) and composited at the end of the step.
const uint kMaxPending = 128u;
Fragment pending[kMaxPending];
bool pendingBack[kMaxPending];
uint pendingCount = 0u;
void keepFragment(uint p, Fragment f, bool back) {
  if (kComposite == 0u) {
    appendLayer(p, f, back);
  } else if (pendingCount < kMaxPending) {
    pending[pendingCount] = f;
    pendingBack[pendingCount] = back;
    ++pendingCount;
  } else {
    atomicAdd(stats.geometryOverflow, 1u);
  }
}
void keep(uint p, uint slot, bool back) { keepFragment(p, loadSlot(p, slot), back); }

float accum(uint p, uint w) { return uintBitsToFloat(lockWords[accumWord(p, w)]); }
void setAccum(uint p, uint w, float v) { lockWords[accumWord(p, w)] = floatBitsToUint(v); }

// Front layers front to back, "under": C += T a c, T *= 1 - a. Back layers back to front,
// "over": Cb = a c + (1 - a) Cb, Tb *= 1 - a. The frame is C + T (Cb + Tb background).
void compositePending(uint p) {
  for (uint i = 1u; i < pendingCount; ++i)  // insertion sort by (depth, id)
    for (uint j = i; j > 0u && fragmentLess(pending[j], pending[j - 1u]); --j) {
      Fragment t = pending[j];
      pending[j] = pending[j - 1u];
      pending[j - 1u] = t;
      bool b = pendingBack[j];
      pendingBack[j] = pendingBack[j - 1u];
      pendingBack[j - 1u] = b;
    }
  vec3 c = vec3(accum(p, 0u), accum(p, 1u), accum(p, 2u));
  float t = accum(p, 3u);
  vec3 cb = vec3(accum(p, 4u), accum(p, 5u), accum(p, 6u));
  float tb = accum(p, 7u);
  for (uint i = 0u; i < pendingCount; ++i) {
    if (pendingBack[i]) continue;
    vec4 f = fragmentColor(pending[i]);
    c += t * f.a * f.rgb;
    t *= 1.0 - f.a;
  }
  for (uint i = pendingCount; i > 0u; --i) {
    if (!pendingBack[i - 1u]) continue;
    vec4 f = fragmentColor(pending[i - 1u]);
    cb = f.a * f.rgb + (1.0 - f.a) * cb;
    tb *= 1.0 - f.a;
  }
  setAccum(p, 0u, c.r);
  setAccum(p, 1u, c.g);
  setAccum(p, 2u, c.b);
  setAccum(p, 3u, t);
  setAccum(p, 4u, cb.r);
  setAccum(p, 5u, cb.g);
  setAccum(p, 6u, cb.b);
  setAccum(p, 7u, tb);
  atomicAdd(stats.composited, pendingCount);
}

// Composite mode, LL variants: this iteration's fragments are the pixel's whole list (the
// list is emptied after each step and the pool reused by the next iteration).
void takeList(uint p, uint backDepth, bool dual) {
  uint node = pixelWords[p];
  for (uint i = 0u; i < 16384u && node != kNoFragment; ++i) {
    Fragment f = loadNode(node);
    keepFragment(p, f, dual && f.x == backDepth);
    node = linkWords[node];
  }
  pixelWords[p] = kNoFragment;
}
void clearSlot(uint p, uint slot) { storeSlot(p, slot, uvec4(0u)); }

// F2B-2P / F2B-3P: keeps the pair (id_min, id_max) this iteration extracted at the front
// (slots 0, 1), and either opens the id window again when the layer is done (at most two
// were left: returns true) or narrows it to (id_min, id_max); resets the iteration's words.
bool takeFrontPair(uint p) {
  uint n = STATE(p, W_CNTF), lo = STATE(p, W_NFLO), hi = STATE(p, W_NFHI);
  if (n > 0u) keep(p, 0u, false);
  if (n > 0u && hi != lo) keep(p, 1u, false);
  clearSlot(p, 0u);
  clearSlot(p, 1u);
  bool done = n <= 2u;
  STATE(p, W_FLO) = done ? 0u : lo;
  STATE(p, W_FHI) = done ? kNone : hi;
  STATE(p, W_NFLO) = kNone;
  STATE(p, W_NFHI) = 0u;
  STATE(p, W_CNTF) = 0u;
  return done;
}

// The end of every step: composite what the iteration gathered (composite mode), then count
// the progress into the stats and the next iteration's predicate word (peel_state.glsl).
void finishStep(uint p, bool worked, bool more) {
  if (kComposite != 0u && pendingCount > 0u) compositePending(p);
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}

#endif
