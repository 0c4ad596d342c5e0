// trim_f2b, trim_dual, trim_2pass (thesis 8.1.2, Alg. 8.9-8.10): peel to the trim answer
// and keep no fragment: 28 state words per pixel (trim_peel_state.glsl), no node pool; the
// rule and the clip plane are spec constants set when the trim is built (PeelMethod).
#include "core/error.h"
#include "core/parameter_error.h"
#include "peel/peel_table.h"

namespace strata::passes {

void configureTrim(const MethodParams& p, PeelLayout& l) {
  if (p.effect.rfind("trim", 0) != 0)
    throw ParameterError("MethodParams::effect",
                         "the trim variants render the trim of the scene: use --effect trim:parity|positive|border");
  if (p.peelComposite)
    throw ParameterError("MethodParams::peelComposite", "the trim variants trim: they have no layers to composite");
  l.stateWords = 28;
  l.keepsPool = false;
  l.trim = true;
}

void configureTrim2pass(const MethodParams& p, PeelLayout& l) {
  configureTrim(p, l);
  l.maxIterations = 1;  // Alg. 8.10 is the loop's single iteration
}

}  // namespace strata::passes
