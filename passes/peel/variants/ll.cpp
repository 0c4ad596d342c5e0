// F2B-LL, DUAL-LL (thesis 6.2.3, Alg. 6.4): a layer's fragments go straight into the
// pixel's list (DUAL-LL: back layers from the pool's end). In composite mode the pool holds
// one iteration's layer at a time: the step composites the list, empties it and resets the
// pool's counters for the next iteration.
#include "peel/peel_table.h"

namespace strata::passes {

void configureLl(const MethodParams&, PeelLayout& l) { l.compositeUsesPool = true; }

}  // namespace strata::passes
