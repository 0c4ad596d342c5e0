// F2B-FP, DUAL-FP, F2B-KB (thesis 6.3.1, Alg. 6.5): the EQUAL pass stores a layer's
// coplanar fragments into a per-pixel array of --coplanar-slots entries (DUAL-FP: one array
// per end); what does not fit is counted.
#include "core/error.h"
#include "core/parameter_error.h"
#include "peel/peel_table.h"

namespace strata::passes {

namespace {
uint32_t coplanarSlots(const MethodParams& p) {
  if (p.coplanarSlots == 0 || p.coplanarSlots > 64)
    throw ParameterError("MethodParams::coplanarSlots", "must be in 1..64");
  return p.coplanarSlots;
}
}  // namespace

void configureF2bFp(const MethodParams& p, PeelLayout& l) {
  l.arrayLength = coplanarSlots(p);
  l.slotFragments = l.arrayLength;  // per-pixel atomic counter gives the position
}

void configureF2bKb(const MethodParams& p, PeelLayout& l) {
  l.arrayLength = coplanarSlots(p);
  l.slotFragments = l.arrayLength;  // the first empty entry, claimed by compare-and-swap
}

void configureDualFp(const MethodParams& p, PeelLayout& l) {
  l.arrayLength = coplanarSlots(p);
  l.slotFragments = 2 * l.arrayLength;  // front array, then back array
}

}  // namespace strata::passes
