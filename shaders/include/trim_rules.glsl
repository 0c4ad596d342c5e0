// Self-trimmed surfaces (thesis ch. 8), GLSL side of engine/scene/trim.h: the static rules
// of 8.1.1 on the point index w, and the per-pixel pick encoding. Keep both in step.
#ifndef STRATA_TRIM_RULES_GLSL
#define STRATA_TRIM_RULES_GLSL

const uint kRuleParity = 0u;    // w odd
const uint kRulePositive = 1u;  // w >= 1
const uint kRuleBorder = 2u;    // alternating border: ceil(w/2) mod 2 = 1

int ceilHalf(int a) { return a >= 0 ? (a + 1) / 2 : -((-a) / 2); }

bool staticRuleInside(int w, uint rule) {
  if (rule == kRuleParity) return (w & 1) != 0;
  if (rule == kRulePositive) return w >= 1;
  return (ceilHalf(w) & 1) != 0;
}

const uint kTrimPickNone = 0u;
const uint kTrimPickCap = 0xfffffffeu;
const uint kTrimFlagOpen = 1u;
const uint kTrimFlagOverflow = 2u;
const uint kTrimFlagUnresolved = 4u;
const uint kTrimFlagCollide = 8u;  // collide: two objects' interiors overlap on the ray

#endif
