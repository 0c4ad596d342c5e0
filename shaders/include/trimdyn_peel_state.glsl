// Per-pixel state of the dynamic-rule trim variants of the peeling family (passes/peel,
// trimdyn_f2b; thesis 8.1.2, Alg. 8.11-8.13 and 8.14 on multi-pass peeling): the 28 words
// of the static trim variants (trim_peel_state.glsl: T_F the layer being counted, T_NEXTF
// the next one, T_DONE / T_PICK / T_PICKZ / T_COLOR the answer, which trim_shade.frag
// shades), then per surface the dynamic walk (DynWalk of trim_dynamic_rules.glsl) and the
// layer's counters, then the pixel's walk. kTrimDynStateWords words per pixel in lockWords.
//
// The peeling passes read the dynamic trim's parameters and state from a copy at the start
// of fillWords (the `<m>.dyn_input` transfer pass, passes/peel/variants/trimdyn.cpp: the
// parameter words at 0, the state at kDynInputState), so the rules read the frame classes
// and the kept bit vectors of this frame's start; the output pass writes the new bit
// vectors into the state itself (it defines DYN_TP / DYN_DS as its own bindings).
#ifndef STRATA_TRIMDYN_PEEL_STATE_GLSL
#define STRATA_TRIMDYN_PEEL_STATE_GLSL
#include "trim_peel_state.glsl"

const uint kDynInputState = 32u;  // fillWords: [0, 24) parameter words, [32, ...) the state
#ifndef DYN_TP
#define DYN_TP(i) fillWords[i]
#define DYN_DS(i) fillWords[kDynInputState + (i)]
#endif
#include "trim_dynamic_rules.glsl"

// Per surface s, at D_SURF + 16 s: the walk and the whole counts (init pass), then what the
// current layer's fragments of the surface add (the layer pass, cleared by every step).
const uint D_SURF = 28u;
const uint D_WC = 0u, D_WR = 1u, D_RK = 2u, D_NC = 3u;
const uint D_BOOLS = 4u;  // bit 0 pr.class (inRef), 1 pc.class (inCur), 2 new classes overflowed
const uint D_BITS = 5u;   // 4 words: the new reference classes (Alg. 8.11 lines 2-5)
const uint D_TOTC = 9u, D_TOTR = 10u;  // the surface's whole S_t / S_r signed counts (open surfaces)
const uint D_LWC = 11u, D_LWR = 12u;   // the layer: sum of +-1 over its S_t / S_r fragments
const uint D_LHAS = 13u;               // the layer: bit 0 an S_t fragment, 1 an S_r one, 2 a reference-only one
// The pixel.
const uint D_TRUSTED = 60u;  // 1: the kept bit vector can be read (bookkeeping intact)
const uint D_FLAGS = 61u;    // pick flags so far (open, violation, overflow)
const uint D_WALK = 62u;     // bit 0 the combined class in front of the layer, 1 found, 2 near plane passed, 3 far plane passed
const uint D_LCUR = 63u;     // the layer: the smallest primitive id of its S_t fragments (kNone: none)
const uint D_ZC = 64u;       // the clip plane's depth at the pixel (float bits)
const uint kTrimDynStateWords = 68u;
// DUAL (trimdyn_dual, kTrimDynDualStateWords): the back end B = T_B walks from the far end on
// frames of a sequence. Per surface at D_BACK + 8 s: its state behind B (pc.index,
// pr.index, pr.count) and what layer B's fragments of the surface add.
const uint D_BACK = 68u;
const uint D_WCB = 0u, D_WRB = 1u, D_RKB = 2u, D_LWCB = 3u, D_LWRB = 4u, D_LHASB = 5u;
const uint D_LCURB = 84u;  // layer B: the smallest primitive id of its S_t fragments
const uint D_CAND = 85u, D_CANDZ = 86u;  // the nearest boundary the back end found (0: none), its depth
const uint D_BWALK = 87u;  // bit 0 the combined class behind B, 1 the back end reached the near plane,
                           // 2 the class at the near plane (then), 3 the class in front of the nearest
                           // layer at or behind the far plane it walked (the far end's class before)
const uint kTrimDynDualStateWords = 88u;
const uint kBackInAll = 1u, kBackNearCrossed = 2u, kBackNearClass = 4u, kBackFarClass = 8u;
uint bWord(uint p, uint s, uint w) { return stateIndex(p, D_BACK + 8u * s + w); }
#define BSTATE(p, s, w) lockWords[bWord(p, s, w)]

uint dWord(uint p, uint s, uint w) { return stateIndex(p, D_SURF + 16u * s + w); }
#define DSTATE(p, s, w) lockWords[dWord(p, s, w)]

DynWalk loadWalk(uint p, uint s) {
  DynWalk w;
  w.wc = int(DSTATE(p, s, D_WC));
  w.wr = int(DSTATE(p, s, D_WR));
  w.rk = DSTATE(p, s, D_RK);
  w.nc = DSTATE(p, s, D_NC);
  uint b = DSTATE(p, s, D_BOOLS);
  w.inRef = (b & 1u) != 0u;
  w.inCur = (b & 2u) != 0u;
  w.newOverflow = (b & 4u) != 0u;
  for (uint k = 0u; k < 4u; ++k) w.newBits[k] = DSTATE(p, s, D_BITS + k);
  return w;
}

void storeWalk(uint p, uint s, DynWalk w) {
  DSTATE(p, s, D_WC) = uint(w.wc);
  DSTATE(p, s, D_WR) = uint(w.wr);
  DSTATE(p, s, D_RK) = w.rk;
  DSTATE(p, s, D_NC) = w.nc;
  DSTATE(p, s, D_BOOLS) = (w.inRef ? 1u : 0u) | (w.inCur ? 2u : 0u) | (w.newOverflow ? 4u : 0u);
  for (uint k = 0u; k < 4u; ++k) DSTATE(p, s, D_BITS + k) = w.newBits[k];
}

const uint kWalkInAll = 1u, kWalkFound = 2u, kWalkNearPassed = 4u, kWalkFarPassed = 8u;
#endif
