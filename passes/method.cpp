#include "method.h"

#include "core/error.h"
#include "zbuffer/zbuffer_pass.h"

namespace strata::passes {

const std::vector<MethodInfo>& methodRegistry() {
  static const std::vector<MethodInfo> registry = {
      {"zbuffer", "z-buffer", "2.4", "1", "depth + colour", Capabilities{false, true, false, false, false, false},
       [](gpu::Context& ctx, const MethodParams&) { return std::make_unique<ZBufferMethod>(ctx); }},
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
