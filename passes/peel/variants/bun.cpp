// BUN (thesis 2.4.2): bounds pass, per-bucket min / max keys, payload pass, a gather step
// that counts what each bucket drops. Its 2 x buckets fragments per pixel live in the node
// pool itself (slot p x 2B + 2b for a bucket's min, + 1 for its max), read by its own fetch
// (CAPTURE_BUN); its state is F, B and three words per bucket (min, max, count).
#include "core/error.h"
#include "core/parameter_error.h"
#include "peel/peel_table.h"

namespace strata::passes {

void configureBun(const MethodParams& p, PeelLayout& l) {
  l.buckets = p.buckets ? p.buckets : 8u;
  if (l.buckets > 64) throw ParameterError("MethodParams::buckets", "must be in 1..64");
  l.stateWords = 2 + 3 * l.buckets;
  l.bunLayout = true;
  l.poolIsSlots = true;
  l.fetch = "bun";
}

}  // namespace strata::passes
