#include "method.h"

#include <algorithm>

#include "ab_fixed/ab_fixed.h"
#include "ab_linked/ab_linked.h"
#include "ab_prefix/ab_prefix.h"
#include "core/error.h"
#include "core/parameter_error.h"
#include "kbuffer/kplus.h"
#include "peel/peel.h"
#include "sbuffer/sbuffer.h"
#include "zbuffer/zbuffer_pass.h"

namespace strata::passes {

namespace {
// The registry with the peeling family's rows (passes/peel/peel_table.cpp) after `after`.
std::vector<MethodInfo> withPeeling(std::vector<MethodInfo> v, const std::string& after) {
  auto at = std::find_if(v.begin(), v.end(), [&](const MethodInfo& m) { return m.name == after; });
  const std::vector<MethodInfo> peel = peelMethodInfos();
  v.insert(at == v.end() ? at : at + 1, peel.begin(), peel.end());
  return v;
}
}  // namespace

const std::vector<MethodInfo>& methodRegistry() {
  // clang-format 14 re-indents the whole table around designated initialisers: kept as written.
  // clang-format off
  static const std::vector<MethodInfo> registry = withPeeling({
      {"zbuffer", "z-buffer", "2.4", "1", "depth + colour", Capabilities{.bounded = true},
       [](gpu::Context& ctx, const MethodParams&) { return std::make_unique<ZBufferMethod>(ctx); }},
      {"ab_fixed", "a-buffer", "2.4.2", "1", "4 + 16*slots B (fixed)",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbFixedMethod>(ctx, p); }},
      {"ab_linked", "a-buffer", "2.4.2", "1", "4 B + 20 B/node (pool)",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbLinkedMethod>(ctx, p); }},
      {"ab_prefix", "a-buffer", "2.4.2, 5.2", "2 + prefix sum", "8 B + 16 B/fragment (exact)",
       Capabilities{.exact = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbPrefixMethod>(ctx, p); }},
      {"sbuffer", "a-buffer", "5.1, 9 (tile hash)", "2 + S counters", "4 B + 4 B/tile + 16 B/fragment (exact)",
       Capabilities{.exact = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<SBufferMethod>(ctx, p); }},
      // The S-buffer with eq. 5.1's hash H(p) = p mod S, beside the tile hash (issue 17).
      {"sbuffer_eq51", "a-buffer", "5.1", "2 + S counters", "8 B + 16 B/fragment (exact)",
       Capabilities{.exact = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<SBufferMethod>(ctx, p, true); }},
      // k-buffers: k nearest per pixel. Capabilities: exact (the k nearest), bounded.
      {"kplus_array", "k+-buffer", "7.1.1-7.1.2", "1", "8 + 16k B (spin lock)",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, false, KPlusMethod::Sync::SpinLock);
       }},
      {"kplus_heap", "k+-buffer", "7.1.2, Alg. 7.7", "1", "8 + 16k B (spin lock)",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, true, KPlusMethod::Sync::SpinLock);
       }},
      {"kplus_array_il", "k+-buffer", "7.1.1 (pixel sync)", "1", "4 + 16k B (interlock)",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true, .needsInterlock = true},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, false, KPlusMethod::Sync::Interlock);
       }},
      {"kplus_heap_il", "k+-buffer", "7.1.1 (pixel sync)", "1", "4 + 16k B (interlock)",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true, .needsInterlock = true},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, true, KPlusMethod::Sync::Interlock);
       }},
      {"kplus_sb", "k+-buffer", "7.1.3", "2 + S counters", "16 B + 16 B x min(f(p), k)",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<KPlusSBufferMethod>(ctx, p); }},
      {"kbuffer", "k-buffer", "1.3.3", "1", "4 + 16k B (no sync)",
       Capabilities{.bounded = true},
       [](gpu::Context& ctx, const MethodParams& p) {
         return std::make_unique<KPlusMethod>(ctx, p, false, KPlusMethod::Sync::None);
       }},
      {"kb_mdt", "k-buffer", "1.3.3", "2", "20k B (32-bit keys)", Capabilities{.bounded = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<KbMdtMethod>(ctx, p); }},
      {"kb_mdt64", "k-buffer", "1.3.3 (future)", "1", "8k B (64-bit depth:colour)",
       Capabilities{.bounded = true, .needsInt64Atomics = true},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<KbMdt64Method>(ctx, p); }},
      // Here: the peeling family and its trim variants (passes/peel/peel_table.cpp).
      {"kb_ab_fixed", "k-buffer", "7.2", "1", "as ab_fixed", Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, MethodParams p) {
         p.keepNearest = true;
         return std::make_unique<AbFixedMethod>(ctx, p);
       }},
      {"kb_ab_linked", "k-buffer", "7.2", "1", "as ab_linked", Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, MethodParams p) {
         p.keepNearest = true;
         return std::make_unique<AbLinkedMethod>(ctx, p);
       }},
      {"kb_ab_sbuffer", "k-buffer", "7.2", "2 + S counters", "as sbuffer",
       Capabilities{.exact = true, .bounded = true, .coplanarityAware = true},
       [](gpu::Context& ctx, MethodParams p) {
         p.keepNearest = true;
         return std::make_unique<SBufferMethod>(ctx, p);
       }},
  }, "kb_mdt64");
  // clang-format on
  return registry;
}

const MethodInfo& findMethod(const std::string& name) {
  std::string known;
  for (const MethodInfo& m : methodRegistry()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw ParameterError("method", "unknown method '" + name + "' (known: " + known + ")");
}

std::string unsupportedReason(const MethodInfo& m, const gpu::DeviceFeatures& f) {
  if (m.caps.needsInt64Atomics && !f.int64BufferAtomics) return "needs shaderBufferInt64Atomics";
  if (m.caps.needsInterlock && !f.fragmentShaderInterlock) return "needs fragmentShaderPixelInterlock";
  if (m.caps.needsConditionalRendering && !f.conditionalRendering) return "needs conditionalRendering";
  return "";
}

std::string unsupportedReason(const MethodInfo& m, const gpu::DeviceFeatures& f, const MethodParams& p) {
  std::string why = unsupportedReason(m, f);
  if (why.empty() && p.culling && !m.caps.culls) why = "no geometry culling (culling: " + cullingVariantNames() + ")";
  if (why.empty() && p.culling && !f.conditionalRendering) why = "culling needs conditionalRendering";
  return why;
}

}  // namespace strata::passes
