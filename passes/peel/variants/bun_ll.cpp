// BUN-LL (thesis 6.2.4): bounds pass, then every fragment into its bucket's list; the pool
// is split evenly per bucket, each with its own address counter, one list head per bucket.
#include "core/error.h"
#include "core/parameter_error.h"
#include "peel/peel_table.h"

namespace strata::passes {

void configureBunLl(const MethodParams& p, PeelLayout& l) {
  l.buckets = p.buckets ? p.buckets : 5u;
  if (l.buckets > 64) throw ParameterError("MethodParams::buckets", "must be in 1..64");
  if (p.peelComposite)
    throw ParameterError("MethodParams::peelComposite",
                         "bun_ll sorts its buckets after the store: it has no pass to composite in");
  l.headsPerBucket = true;
  l.fetch = "bun_ll";
}

}  // namespace strata::passes
