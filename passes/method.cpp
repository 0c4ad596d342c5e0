#include "method.h"

#include "core/error.h"
#include "ab_fixed/ab_fixed.h"
#include "ab_linked/ab_linked.h"
#include "ab_prefix/ab_prefix.h"
#include "sbuffer/sbuffer.h"
#include "zbuffer/zbuffer_pass.h"

namespace strata::passes {

const std::vector<MethodInfo>& methodRegistry() {
  static const std::vector<MethodInfo> registry = {
      {"zbuffer", "z-buffer", "2.4", "1", "depth + colour", Capabilities{false, true, false, false, false, false},
       [](gpu::Context& ctx, const MethodParams&) { return std::make_unique<ZBufferMethod>(ctx); }},
      {"ab_fixed", "a-buffer", "2.4.2", "1", "4 + 16*slots B (fixed)", Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbFixedMethod>(ctx, p); }},
      {"ab_linked", "a-buffer", "2.4.2", "1", "4 B + 20 B/node (pool)", Capabilities{true, true, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbLinkedMethod>(ctx, p); }},
      {"ab_prefix", "a-buffer", "2.4.2, 5.2", "2 + prefix sum", "8 B + 16 B/fragment (exact)",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<AbPrefixMethod>(ctx, p); }},
      {"sbuffer", "a-buffer", "5.1", "2 + S counters", "8 B + 16 B/fragment (exact)",
       Capabilities{true, false, true, false, false, false},
       [](gpu::Context& ctx, const MethodParams& p) { return std::make_unique<SBufferMethod>(ctx, p); }},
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

}  // namespace strata::passes
