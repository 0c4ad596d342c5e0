#version 460
// The per-pixel step after each iteration of a peeling method (passes/peel), one STEP_*
// define per method family: keeps the fragments the iteration extracted (appending them to
// the pixel's list), moves the pixel to its next layer or identifier window, resets the
// iteration's words, and counts the pixels left to peel into the next iteration's predicate
// word: conditional rendering skips the iterations after the last one on the GPU, without a
// CPU round trip (thesis 6.4).
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "peel_state.glsl"
#if defined(STEP_F2B)
layout(set = 0, binding = 0, rgba32ui) uniform readonly uimage2D peeled;
#endif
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


void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
#if defined(STEP_RESET)
  // Start of a frame: nothing peeled, every window open, every min/max empty.
  for (uint w = 0u; w < kStateWords; ++w) STATE(p, w) = 0u;
  if (kBunLayout != 0u) {
    STATE(p, W_F) = kNone;
    for (uint b = 0u; b < kBuckets; ++b) lockWords[bucketWord(p, b, 0u)] = kNone;
  } else {
    STATE(p, W_F) = kNone;
    STATE(p, W_FHI) = kNone;
    STATE(p, W_BHI) = kNone;
    STATE(p, W_NEXTF) = kNone;
    STATE(p, W_NFLO) = kNone;
    STATE(p, W_NBLO) = kNone;
  }
  if (kComposite != 0u) {
    lockWords[accumWord(p, 3u)] = floatBitsToUint(1.0);  // nothing in front: fully transmissive
    lockWords[accumWord(p, 7u)] = floatBitsToUint(1.0);
  }
  return;
#endif
#if defined(STEP_LL) || defined(STEP_DUAL_LL)
  // Composite mode: the pool holds one iteration's layer at a time (takeList empties the
  // lists); the next iteration appends from the start again. No invocation of this step
  // appends (composite mode gathers, it does not append), so resetting here is race-free.
  if (kComposite != 0u && p == 0u) {
    sharedCounters[0] = 0u;
    sharedCounters[1] = 0u;
    sharedCounters[2] = 0u;
  }
#endif
  bool worked = false, more = false;
#if defined(STEP_RESET)
#elif defined(STEP_INIT)
  // After the initial pass: pixels with a fragment start peeling.
  more = STATE(p, W_F) != kNone;
#elif defined(STEP_F2B)
  uvec4 f = imageLoad(peeled, ivec2(p % params.width, p / params.width));
  if (f.z != 0u) {  // a fragment behind the last layer
    keepFragment(p, f, false);
    STATE(p, W_LAST) = f.x;
    STATE(p, W_STARTED) = 1u;
    worked = more = true;
  }
#elif defined(STEP_LL) || defined(STEP_FP) || defined(STEP_KB)
  // F2B-LL / -FP / -KB: the layer of this iteration is finished in one go.
  uint n = STATE(p, W_CNTF);
  if (n > 0u) {
#if !defined(STEP_LL)
    for (uint i = 0u; i < kArrayLength; ++i) {
      Fragment f = loadSlot(p, i);
      if (f.z != 0u) keepFragment(p, f, false);
      clearSlot(p, i);
    }
#else
    if (kComposite != 0u) takeList(p, 0u, false);
#endif
    STATE(p, W_LAST) = STATE(p, W_NEXTF);
    STATE(p, W_STARTED) = 1u;
    STATE(p, W_CNTF) = 0u;
    worked = more = true;
  }
#elif defined(STEP_3P)
  // F2B-3P: two fragments of the layer per iteration; the layer is finished when the counter
  // had at most two left, else the identifier window narrows to (id_min, id_max).
  if (STATE(p, W_CNTF) > 0u) {
    if (takeFrontPair(p)) {
      STATE(p, W_LAST) = STATE(p, W_NEXTF);
      STATE(p, W_STARTED) = 1u;
    }
    worked = more = true;
  }
#elif defined(STEP_2P)
  // F2B-2P (Alg. 6.3): as F2B-3P, but the next layer comes from the extraction pass.
  if (STATE(p, W_F) != kNone) {
    if (takeFrontPair(p)) STATE(p, W_F) = STATE(p, W_NEXTF);
    STATE(p, W_NEXTF) = kNone;
    worked = true;
    more = STATE(p, W_F) != kNone;
  }
#elif defined(STEP_DUAL) || defined(STEP_DUAL_LL) || defined(STEP_DUAL_FP)
  // DUAL, DUAL-LL, DUAL-FP: both ends peeled; the next min-max pair replaces them (one layer
  // left: B = F, the back end rests).
  uint F = STATE(p, W_F);
  if (F != kNone) {
    uint B = STATE(p, W_B);
#if defined(STEP_DUAL_LL)
    if (kComposite != 0u) takeList(p, B > F ? B : kNone, true);
#endif
#if defined(STEP_DUAL)
    if (STATE(p, W_CLAIMF) != 0u) keep(p, 0u, false);
    if (B > F && STATE(p, W_CLAIMB) != 0u) keep(p, 1u, true);
    clearSlot(p, 0u);
    clearSlot(p, 1u);
    STATE(p, W_CLAIMF) = 0u;
    STATE(p, W_CLAIMB) = 0u;
#elif defined(STEP_DUAL_FP)
    uint nf = min(STATE(p, W_CNTF), kArrayLength), nb = min(STATE(p, W_CNTB), kArrayLength);
    for (uint i = 0u; i < nf; ++i) keep(p, i, false);
    for (uint i = 0u; i < nb; ++i) keep(p, kArrayLength + i, true);
    STATE(p, W_CNTF) = 0u;
    STATE(p, W_CNTB) = 0u;
#endif
    uint nextF = STATE(p, W_NEXTF), nextB = STATE(p, W_NEXTB);
    STATE(p, W_F) = nextF;
    STATE(p, W_B) = nextF == kNone ? 0u : nextB;
    STATE(p, W_NEXTF) = kNone;
    STATE(p, W_NEXTB) = 0u;
    worked = true;
    more = nextF != kNone;
  }
#elif defined(STEP_DUAL_2P)
  // DUAL-2P (6.2.2): F2B-2P at both ends. An end whose counter had at most two left moves to
  // the next min (front) / max (back) strictly between them; with nothing between, a back
  // end still peeling becomes the front one.
  uint F = STATE(p, W_F);
  if (F != kNone) {
    uint B = STATE(p, W_B);
    bool backActive = B > F;
    uint nf = STATE(p, W_CNTF), nb = STATE(p, W_CNTB);
    uint flo = STATE(p, W_NFLO), fhi = STATE(p, W_NFHI), blo = STATE(p, W_NBLO), bhi = STATE(p, W_NBHI);
    if (nf > 0u) keep(p, 0u, false);
    if (nf > 0u && fhi != flo) keep(p, 1u, false);
    if (backActive && nb > 0u) keep(p, 2u, true);
    if (backActive && nb > 0u && bhi != blo) keep(p, 3u, true);
    for (uint i = 0u; i < 4u; ++i) clearSlot(p, i);
    bool frontDone = nf <= 2u, backDone = !backActive || nb <= 2u;
    uint nextF = STATE(p, W_NEXTF), nextB = STATE(p, W_NEXTB);
    bool between = backActive && nextF != kNone;
    uint newF = F, newB = B;
    uint wflo = frontDone ? 0u : flo, wfhi = frontDone ? kNone : fhi;
    uint wblo = backDone ? 0u : blo, wbhi = backDone ? kNone : bhi;
    if (frontDone && backDone) {
      newF = between ? nextF : kNone;
      newB = between ? nextB : 0u;
    } else if (frontDone) {  // the back end goes on
      if (between) {
        newF = nextF;
      } else {
        newF = B;
        newB = B;  // one end left: it peels as the front
        wflo = wblo;
        wfhi = wbhi;
      }
    } else if (!backDone) {
      // both go on
    } else {  // the front goes on, the back moves inwards
      newB = between ? nextB : F;
    }
    STATE(p, W_F) = newF;
    STATE(p, W_B) = newB;
    STATE(p, W_FLO) = wflo;
    STATE(p, W_FHI) = wfhi;
    STATE(p, W_BLO) = newB > newF ? wblo : 0u;
    STATE(p, W_BHI) = newB > newF ? wbhi : kNone;
    STATE(p, W_NEXTF) = kNone;
    STATE(p, W_NEXTB) = 0u;
    STATE(p, W_NFLO) = kNone;
    STATE(p, W_NFHI) = 0u;
    STATE(p, W_NBLO) = kNone;
    STATE(p, W_NBHI) = 0u;
    STATE(p, W_CNTF) = 0u;
    STATE(p, W_CNTB) = 0u;
    worked = true;
    more = newF != kNone;
  }
#elif defined(STEP_BUN)
  // BUN gather: each bucket's min and max fragment are kept; the rest of a bucket is lost,
  // and counted.
  for (uint b = 0u; b < kBuckets; ++b) {
    uint n = lockWords[bucketWord(p, b, 2u)];
    if (n == 0u) continue;
    // The kept fragments stay where they are (the resolve reads the slots); composite
    // mode composites them here.
    uint kept = 0u;
    for (uint e = 0u; e < 2u; ++e) {
      Fragment f = loadNode(p * 2u * kBuckets + 2u * b + e);
      if (f.z == 0u) continue;
      ++kept;
      if (kComposite != 0u) keepFragment(p, f, false);
    }
    if (n > kept) atomicAdd(stats.geometryOverflow, n - kept);
  }
#else
#error "no STEP_ selected"
#endif
  if (kComposite != 0u && pendingCount > 0u) compositePending(p);
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
