// The peeling family as a table (thesis 2.4.2, chapter 6, 8.1.2): one row per variant with
// its geometry passes (before the loop, per iteration, after it), its per-pixel steps, its
// extraction slots, whether it culls (6.4) and its thesis section. The loop that runs a row
// is shared (peel_loop.cpp: one graph pass per geometry pass, step, culling query and
// combine of every iteration); culling is peel_cull.cpp. A variant whose C++ side has its
// own logic (parameters, state layout, pool shape) has a short file in variants/ that fills
// its PeelLayout; its GLSL is shaders/peel/<variant>/ (or shaders/trim/).
//
// Adding a variant: a PeelVariant value, one row in peel_table.cpp, its shaders (one .frag
// per geometry pass, one .comp per step, each including the shared parts), and, if it
// needs its own parameters or state, one file in variants/ (passes/README.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "method.h"

namespace strata::passes {

// Trim variants (thesis 8.1.2; passes/peel/trim_peel.h says what they compute): TrimF2b,
// TrimDual peel until every pixel has its answer; Trim2pass is Alg. 8.9 + 8.10; TrimDynF2b
// is the dynamic rules' walk (Alg. 8.11-8.13, 8.14) on F2B peeling (variants/trimdyn.cpp).
enum class PeelVariant {
  F2b,
  Dual,
  Bun,
  F2b2p,
  F2b3p,
  Dual2p,
  F2bLl,
  DualLl,
  BunLl,
  F2bFp,
  DualFp,
  F2bKb,
  TrimF2b,
  TrimDual,
  Trim2pass,
  TrimDynF2b,
  TrimDynDual
};

/// The depth attachment of a geometry pass: none (storage atomics find the layer), LESS with
/// writes (the next layer behind the last one), EQUAL without writes (the layer's fragments).
enum class PeelDepth { None, Less, Equal };

struct PeelGeometryPass {
  const char* shader;  // fragment shader (embedded name, e.g. "peel_f2b.frag")
  PeelDepth depth;
};

/// What a variant's parameters decide (filled with the row's defaults, then by its
/// configure hook in variants/).
struct PeelLayout {
  uint32_t stateWords = 16;         // per-pixel state words (peel_state.glsl), before composite's 8
  uint32_t slotFragments = 0;       // extraction slots (uvec4) per pixel
  uint32_t arrayLength = 0;         // FP / KB: coplanar fragments per layer (spec 13)
  uint32_t buckets = 1;             // BUN / BUN-LL (spec 10)
  bool bunLayout = false;           // BUN's state layout (spec 15)
  bool poolIsSlots = false;         // BUN: 2 x buckets nodes per pixel, no list
  bool headsPerBucket = false;      // BUN-LL: one list per bucket
  bool keepsPool = true;            // false: no kept layers (trim)
  bool compositeUsesPool = false;   // LL: with --peel-composite the pool holds one iteration's layer
  bool trim = false;                // a trim variant (pick buffer, trim spec constants)
  bool dynTrim = false;             // a dynamic-rule trim variant (PeelMethod::buildDynTrim only)
  uint32_t maxIterations = 0;       // 0: from --max-passes
  std::string fetch = "ab_linked";  // the capture include of its resolves
};

struct PeelRow {
  PeelVariant variant;
  const char* name;
  const char* family;  // "depth peeling" or "trim"
  const char* thesis;
  const char* passes;                                   // geometry passes, as a formula (vkbench --list)
  const char* memory;                                   // per-pixel storage, as a formula
  Capabilities caps;                                    // caps.culls: a Z-buffer variant, --culling (6.4) applies
  std::vector<PeelGeometryPass> init;                   // geometry passes before the loop
  const char* initStep;                                 // step after them ("" none)
  std::vector<PeelGeometryPass> iteration;              // geometry passes of one iteration
  const char* iterationStep;                            // step after each iteration ("" none: no loop)
  std::vector<PeelGeometryPass> final;                  // geometry passes after the loop (trim: shade)
  bool terminalIteration;                               // Z-buffer variants: one more iteration finds nothing left
  bool colourTarget;                                    // F2B: the layer lands in an RGBA32UI target the step reads
  uint32_t slotFragments;                               // extraction slots per pixel (the hook may change it)
  void (*configure)(const MethodParams&, PeelLayout&);  // variants/*.cpp; nullptr: the row's defaults
};

/// Every row, in the order of the method registry.
const std::vector<PeelRow>& peelTable();
const PeelRow& peelRow(PeelVariant v);
/// The rows that cull (caps.culls), comma separated: the one list every message uses.
std::string cullingVariantNames();
/// The method registry's entries of the peeling family, made from the table.
std::vector<MethodInfo> peelMethodInfos();

// Configure hooks of the variants with their own logic (variants/*.cpp).
void configureBun(const MethodParams& p, PeelLayout& l);
void configureBunLl(const MethodParams& p, PeelLayout& l);
void configureF2bFp(const MethodParams& p, PeelLayout& l);
void configureDualFp(const MethodParams& p, PeelLayout& l);
void configureF2bKb(const MethodParams& p, PeelLayout& l);
void configureLl(const MethodParams& p, PeelLayout& l);
void configureTrim(const MethodParams& p, PeelLayout& l);
void configureTrim2pass(const MethodParams& p, PeelLayout& l);
void configureTrimDyn(const MethodParams& p, PeelLayout& l);
void configureTrimDynDual(const MethodParams& p, PeelLayout& l);

}  // namespace strata::passes
