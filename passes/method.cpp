#include "method.h"

#include "ab_fixed/ab_fixed.h"
#include "ab_linked/ab_linked.h"
#include "ab_prefix/ab_prefix.h"
#include "core/error.h"
#include "kbuffer/kplus.h"
#include "peel/peel.h"
#include "sbuffer/sbuffer.h"
#include "zbuffer/zbuffer_pass.h"

namespace strata::passes {

const std::vector<MethodInfo>& methodRegistry() {
  static const std::vector<MethodInfo> registry = {
      {"zbuffer", "z-buffer", "2.4", "1", "depth + colour", Capabilities{false, true, false, false, false, false},
       [](gpu::Context& ctx, const MethodParams&) { return std::make_unique<ZBufferMethod>(ctx); }},
      {"ab_fixed", "a-buffer", "2.4.2", "1", "4 + 16*slots B (fixed)",
       Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbFixedMethod>(ctx, p); }},
      {"ab_linked", "a-buffer", "2.4.2", "1", "4 B + 20 B/node (pool)",
       Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbLinkedMethod>(ctx, p); }},
      {"ab_prefix", "a-buffer", "2.4.2, 5.2", "2 + prefix sum", "8 B + 16 B/fragment (exact)",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbPrefixMethod>(ctx, p); }},
      {"sbuffer", "a-buffer", "5.1, 9 (tile hash)", "2 + S counters", "4 B + 4 B/tile + 16 B/fragment (exact)",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<SBufferMethod>(ctx, p); }},
      // The S-buffer with eq. 5.1's hash H(p) = p mod S, beside the tile hash (issue 17).
      {"sbuffer_eq51", "a-buffer", "5.1", "2 + S counters", "8 B + 16 B/fragment (exact)",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<SBufferMethod>(ctx, p, true); }},
      // k-buffers: k nearest per pixel. Capabilities: exact (the k nearest), bounded.
      {"kplus_array", "k+-buffer", "7.1.1-7.1.2", "1", "8 + 16k B (spin lock)",
       Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, false, KPlusMethod::Sync::SpinLock);
       }},
      {"kplus_heap", "k+-buffer", "7.1.2, Alg. 7.7", "1", "8 + 16k B (spin lock)",
       Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, true, KPlusMethod::Sync::SpinLock);
       }},
      {"kplus_array_il", "k+-buffer", "7.1.1 (pixel sync)", "1", "4 + 16k B (interlock)",
       Capabilities{true, true, true, false, true, false},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, false, KPlusMethod::Sync::Interlock);
       }},
      {"kplus_heap_il", "k+-buffer", "7.1.1 (pixel sync)", "1", "4 + 16k B (interlock)",
       Capabilities{true, true, true, false, true, false},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, true, KPlusMethod::Sync::Interlock);
       }},
      {"kplus_sb", "k+-buffer", "7.1.3", "2 + S counters", "16 B + 16 B x min(f(p), k)",
       Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<KPlusSBufferMethod>(ctx, p); }},
      {"kbuffer", "k-buffer", "1.3.3", "1", "4 + 16k B (no sync)",
       Capabilities{false, true, false, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, false, KPlusMethod::Sync::None);
       }},
      {"kb_mdt", "k-buffer", "1.3.3", "2", "20k B (32-bit keys)", Capabilities{false, true, false, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<KbMdtMethod>(ctx, p); }},
      {"kb_mdt64", "k-buffer", "1.3.3 (future)", "1", "8k B (64-bit depth:colour)",
       Capabilities{false, true, false, true, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<KbMdt64Method>(ctx, p); }},
      {"f2b", "depth peeling", "2.4.2", "one per layer (+1)", "64 + 20 B",
       Capabilities{false, true, false, false, false, false, true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::F2b); }},
      {"dual", "depth peeling", "2.4.2", "1 + one per 2 layers", "64 + 32 B",
       Capabilities{false, true, false, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::Dual); }},
      {"bun", "depth peeling", "2.4.2", "3 (bounds, keys, payload)", "8 + 12 B x buckets + 32 B x buckets",
       Capabilities{false, true, false, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::Bun); }},
      {"f2b_2p", "depth peeling", "6.2.1, Alg. 6.3", "1 + 2 per pair of coplanar fragments", "64 + 32 B",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::F2b2p); }},
      {"f2b_3p", "depth peeling", "6.2.1", "3 per pair of coplanar fragments (+3)", "64 + 4 + 32 B",
       Capabilities{true, false, true, false, false, false, true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::F2b3p); }},
      {"dual_2p", "depth peeling", "6.2.2", "1 + 2 per iteration (2 per end)", "64 + 64 B",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::Dual2p); }},
      {"f2b_ll", "depth peeling", "6.2.3, Alg. 6.4", "2 per layer (+2)", "64 + 4 B + pool",
       Capabilities{true, false, true, false, false, false, true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::F2bLl); }},
      {"dual_ll", "depth peeling", "6.2.3", "1 + one per 2 layers", "64 B + pool (both ends)",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::DualLl); }},
      {"bun_ll", "depth peeling", "6.2.4", "2 (bounds, store)", "64 + 4 B x buckets + pool split per bucket",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::BunLl); }},
      {"f2b_fp", "depth peeling", "6.3.1, Alg. 6.5", "2 per layer (+2)", "64 + 4 + 16 B x slots",
       Capabilities{false, true, true, false, false, false, true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::F2bFp); }},
      {"dual_fp", "depth peeling", "6.3.1", "1 + one per 2 layers", "64 + 32 B x slots",
       Capabilities{false, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::DualFp); }},
      {"f2b_kb", "depth peeling", "6.3.1, Alg. 6.5", "2 per layer (+2)", "64 + 4 + 16 B x slots",
       Capabilities{false, true, true, false, false, false, true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::F2bKb); }},
      // Trim variants that are their own pass nodes (passes/peel/trim_peel.h): the answer per
      // pixel (the boundary fragment or the cap) and the pick buffer; --effect trim:RULE.
      {"trim_f2b", "trim", "8.1.2 (F2B)", "1 + one per layer up to the boundary + 1 (shade)", "96 B",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<PeelMethod>(ctx, p, PeelVariant::TrimF2b); }},
      {"trim_dual", "trim", "8.1.2 (DUAL)", "1 + one per 2 layers up to the boundary + 1 (shade)", "96 B",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<PeelMethod>(ctx, p, PeelVariant::TrimDual);
       }},
      {"trim_2pass", "trim", "8.1.2, Alg. 8.9-8.10", "2 + 1 (shade)", "96 B",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<PeelMethod>(ctx, p, PeelVariant::Trim2pass);
       }},
      {"kb_ab_fixed", "k-buffer", "7.2", "1", "as ab_fixed", Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, MethodParams p) {
         p.keepNearest = true;
         return std::make_unique<AbFixedMethod>(ctx, p);
       }},
      {"kb_ab_linked", "k-buffer", "7.2", "1", "as ab_linked", Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, MethodParams p) {
         p.keepNearest = true;
         return std::make_unique<AbLinkedMethod>(ctx, p);
       }},
      {"kb_ab_sbuffer", "k-buffer", "7.2", "2 + S counters", "as sbuffer",
       Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, MethodParams p) {
         p.keepNearest = true;
         return std::make_unique<SBufferMethod>(ctx, p);
       }},
  };
  return registry;
}

const MethodInfo& findMethod(const std::string& name) {
  std::string known;
  for (const MethodInfo& m : methodRegistry()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw InputError("--methods", "unknown method '" + name + "' (known: " + known + ")");
}

std::string unsupportedReason(const MethodInfo& m, const gpu::DeviceFeatures& f) {
  if (m.caps.needsInt64Atomics && !f.int64BufferAtomics) return "needs shaderBufferInt64Atomics";
  if (m.caps.needsInterlock && !f.fragmentShaderInterlock) return "needs fragmentShaderPixelInterlock";
  if (m.caps.needsConditionalRendering && !f.conditionalRendering) return "needs conditionalRendering";
  return "";
}

std::string unsupportedReason(const MethodInfo& m, const gpu::DeviceFeatures& f, const MethodParams& p) {
  std::string why = unsupportedReason(m, f);
  if (why.empty() && p.culling && !m.caps.culls)
    why = "no geometry culling (--culling: f2b, f2b_3p, f2b_ll, f2b_fp, f2b_kb)";
  if (why.empty() && p.culling && !f.conditionalRendering) why = "--culling needs conditionalRendering";
  return why;
}

}  // namespace strata::passes
