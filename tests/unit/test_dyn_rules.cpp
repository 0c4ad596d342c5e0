// The dynamic trim rules (thesis 8.1.1) and the CPU reference walk of Alg. 8.11-8.13
// (passes/trim/dyn_reference) on synthetic fragment lists: the rules' definitions, the
// properties the thesis names (extension-normal confluence, complement symmetry of the
// constructive rule, component homogeneity of the homogeneous rule) over random lists, and
// the bookkeeping of the reference frame's bit vector.
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "trim/dyn_reference.h"
#include "trim/dyn_render.h"

using namespace strata;
using namespace strata::passes;

namespace {

// A 1 x 1 frame from (depth, object, triangle, front) fragments, sorted as the reference is.
struct Frag {
  float depth;
  uint32_t object, triangle;
  bool front;
};
ReferenceFrame frameOf(std::vector<Frag> fs, uint32_t triangles) {
  ReferenceFrame r;
  r.width = r.height = 1;
  r.begin = {0, static_cast<uint32_t>(fs.size())};
  for (const Frag& f : fs) {
    FragmentWords w{};
    std::memcpy(&w[0], &f.depth, 4);
    w[2] = f.triangle + 1 + f.object * triangles;
    w[3] = (f.front ? 1u : 0u) | (f.object << 8);
    r.fragments.push_back(w);
  }
  std::sort(r.fragments.begin(), r.fragments.end(), fragmentLess);
  return r;
}

DynTrimSetup setupOf(DynamicRule rule, uint32_t triangles) {
  DynTrimSetup s;
  s.rule = rule;
  s.triangles = triangles;
  s.primitiveBase[0] = 0;
  s.primitiveBase[1] = triangles;
  return s;
}

// A random pixel: reference surface crossings (alternating facing, closed) and a current
// surface that keeps some of them (frame class 2), moves others (class 0 + 1 copies).
struct RandomPixel {
  ReferenceFrame frame;
  std::vector<bool> moved;
};
RandomPixel randomPixel(std::mt19937& rng, uint32_t triangles) {
  RandomPixel p;
  p.moved.assign(triangles, false);
  std::uniform_real_distribution<float> depth(0.05f, 0.95f);
  std::vector<Frag> fs;
  const uint32_t crossings = 2 * (1 + rng() % 4);
  for (uint32_t t = 0; t < crossings && t < triangles; ++t) {
    const bool front = (t % 2) == 0;
    const float d = depth(rng);
    if (rng() % 3 == 0) {
      p.moved[t] = true;
      fs.push_back({d, 1, t, front});                                       // where it was (S_r)
      fs.push_back({std::min(d + depth(rng) * 0.3f, 0.99f), 0, t, front});  // where it is (S_t)
    } else {
      fs.push_back({d, 0, t, front});  // unmoved: S_t's copy
      fs.push_back({d, 1, t, front});  // and S_r's, skipped
    }
  }
  p.frame = frameOf(fs, triangles);
  return p;
}

// The distinct depths of S_r's fragments (the groups its bit vector indexes).
size_t refGroupsOf(const RandomPixel& p, uint32_t triangles) {
  std::vector<uint32_t> depths;
  for (const auto& w : p.frame.fragments) {
    const uint32_t obj = w[3] >> 8, tri = w[2] - 1 - obj * triangles;
    if (obj == 1 ? p.moved[tri] : !p.moved[tri]) depths.push_back(w[0]);
  }
  std::sort(depths.begin(), depths.end());
  return static_cast<size_t>(std::unique(depths.begin(), depths.end()) - depths.begin());
}

}  // namespace

TEST(DynRules, Definitions) {
  for (int wr = -3; wr <= 3; ++wr)
    for (int wc = wr - 1; wc <= wr + 1; ++wc)
      for (bool in : {false, true}) {
        const bool ch = wc != wr;
        EXPECT_EQ(dynamicRuleInside(wc, wr, in, DynamicRule::ConstructiveOr), in || ch);
        EXPECT_EQ(dynamicRuleInside(wc, wr, in, DynamicRule::ConstructiveAnd), in && ch);
        EXPECT_EQ(dynamicRuleInside(wc, wr, in, DynamicRule::ConstructiveAndNot), in && !ch);
        // Confluent: the thesis' first form, ceil((w' - w) / 2) % 2 where the index changed.
        const bool first = ch ? (ceilHalf(wc - wr) % 2 + 2) % 2 == 1 : in;
        EXPECT_EQ(dynamicRuleInside(wc, wr, in, DynamicRule::Confluent), first);
        EXPECT_EQ(dynamicRuleInside(wc, wr, in, DynamicRule::Homogeneous), first);
      }
  EXPECT_EQ(dynamicRuleFromName("confluent", "x"), DynamicRule::Confluent);
  EXPECT_EQ(dynamicRuleFromName("constructive", "x"), DynamicRule::ConstructiveOr);
  try {
    dynamicRuleFromName("sticky", "--rule");
    FAIL() << "unknown rule accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--rule: unknown dynamic trim rule 'sticky'"), std::string::npos) << e.what();
  }
}

TEST(DynRules, FirstFrameIsTheStaticBorderRule) {
  // Everything unmoved: the classes are the alternating border rule's at every gap.
  std::mt19937 rng(5);
  for (int it = 0; it < 200; ++it) {
    std::vector<Frag> fs;
    const uint32_t n = 1 + rng() % 8;
    for (uint32_t t = 0; t < n; ++t) {
      const float d = 0.1f + 0.8f * float(rng() % 1000) / 1000.0f;
      const bool front = rng() % 2 == 0;
      fs.push_back({d, 0, t, front});
      fs.push_back({d, 1, t, front});
    }
    for (DynamicRule rule : {DynamicRule::ConstructiveOr, DynamicRule::ConstructiveAndNot, DynamicRule::Confluent,
                             DynamicRule::Homogeneous}) {
      DynTrimReference ref(1, 1, setupOf(rule, n));
      std::vector<DynTrace> tr;
      const auto px = ref.frame(frameOf(fs, n), std::vector<bool>(n, false), DynFrameKind::First, &tr);
      for (size_t g = 0; g < tr[0].inCur.size(); ++g) {
        EXPECT_EQ(tr[0].wc[g], tr[0].wr[g]);
        EXPECT_EQ(tr[0].inCur[g], staticRuleInside(tr[0].wc[g], TrimRule::Border)) << g;
      }
      EXPECT_EQ(px[0].flags & kTrimFlagViolation, 0u);
      EXPECT_TRUE(ref.keptValid(0));
      EXPECT_EQ(ref.kept(0), tr[0].inCur);  // gap classes kept (every group holds a current fragment)
    }
  }
}

TEST(DynRules, ConfluenceOnRandomLists) {
  // Extension-normal confluence: index up -> interior, down -> exterior, equal -> as in S_r.
  std::mt19937 rng(11);
  for (int it = 0; it < 500; ++it) {
    RandomPixel p = randomPixel(rng, 8);
    DynTrimReference ref(1, 1, setupOf(DynamicRule::Confluent, 8));
    std::vector<bool> seed;
    const size_t refGroups = refGroupsOf(p, 8);
    for (size_t k = 0; k <= refGroups; ++k) seed.push_back(rng() % 2 == 0);
    std::vector<DynTrace> tr;
    const ReferenceFrame& f = p.frame;
    ref.setKept(0, seed);
    const auto px = ref.frame(f, p.moved, DynFrameKind::Follow, &tr);
    ASSERT_EQ(px[0].flags & kTrimFlagOverflow, 0u);
    for (size_t g = 0; g < tr[0].inCur.size(); ++g) {
      if (tr[0].wc[g] > tr[0].wr[g])
        EXPECT_TRUE(tr[0].inCur[g]);
      else if (tr[0].wc[g] < tr[0].wr[g])
        EXPECT_FALSE(tr[0].inCur[g]);
      else
        EXPECT_EQ(tr[0].inCur[g], tr[0].inRef[g]);
    }
  }
}

TEST(DynRules, ConstructiveComplementSymmetry) {
  // The complement (reference classes negated) with additive and subtractive swapped gives
  // the complement of the result, at every gap.
  std::mt19937 rng(23);
  for (int it = 0; it < 500; ++it) {
    RandomPixel p = randomPixel(rng, 8);
    const size_t refGroups = refGroupsOf(p, 8);
    std::vector<bool> classes, complement;
    for (size_t k = 0; k <= refGroups; ++k) classes.push_back(rng() % 2 == 0);
    for (bool c : classes) complement.push_back(!c);
    for (auto [a, b] : {std::pair{DynamicRule::ConstructiveOr, DynamicRule::ConstructiveAndNot},
                        std::pair{DynamicRule::ConstructiveAndNot, DynamicRule::ConstructiveOr}}) {
      DynTrimReference ra(1, 1, setupOf(a, 8)), rb(1, 1, setupOf(b, 8));
      ra.setKept(0, classes);
      rb.setKept(0, complement);
      std::vector<DynTrace> ta, tb;
      const auto pa = ra.frame(p.frame, p.moved, DynFrameKind::Follow, &ta);
      const auto pb = rb.frame(p.frame, p.moved, DynFrameKind::Follow, &tb);
      ASSERT_EQ(ta[0].inCur.size(), tb[0].inCur.size());
      for (size_t g = 0; g < ta[0].inCur.size(); ++g) EXPECT_NE(ta[0].inCur[g], tb[0].inCur[g]) << g;
      EXPECT_EQ(pa[0].pick, pb[0].pick);  // the same boundary is shown
    }
  }
}

TEST(DynRules, HomogeneousReportsMovingATrimmedOffPart) {
  // S_r: an outer shell (front at 0.2, back at 0.8) holding a trimmed-off sheet pair inside
  // (0.4 / 0.5, both sides interior). Moving that sheet (triangle 2) is what the homogeneous
  // rule forbids: reported, not rendered as if nothing happened.
  const uint32_t T = 4;
  std::vector<Frag> fs = {{0.2f, 0, 0, true},  {0.2f, 1, 0, true},   {0.8f, 0, 1, false}, {0.8f, 1, 1, false},
                          {0.4f, 1, 2, false}, {0.45f, 0, 2, false}, {0.5f, 0, 3, true},  {0.5f, 1, 3, true}};
  std::vector<bool> moved = {false, false, true, false};
  for (DynamicRule rule : {DynamicRule::Confluent, DynamicRule::Homogeneous}) {
    DynTrimReference ref(1, 1, setupOf(rule, T));
    ref.setKept(0, {false, true, true, true, false});  // out | in | in (trimmed-off sheets) | in | out
    const auto px = ref.frame(frameOf(fs, T), moved, DynFrameKind::Follow);
    if (rule == DynamicRule::Homogeneous) {
      EXPECT_NE(px[0].flags & kTrimFlagViolation, 0u);
      EXPECT_EQ(ref.violations, 1u);
    } else {
      EXPECT_EQ(px[0].flags & kTrimFlagViolation, 0u);
    }
    EXPECT_EQ(px[0].pick, 1u);  // the outer front
  }
  // Moving the outer shell's front (a border) is allowed.
  std::vector<Frag> ok = {{0.2f, 1, 0, true},  {0.25f, 0, 0, true}, {0.8f, 0, 1, false}, {0.8f, 1, 1, false},
                          {0.4f, 0, 2, false}, {0.4f, 1, 2, false}, {0.5f, 0, 3, true},  {0.5f, 1, 3, true}};
  DynTrimReference ref(1, 1, setupOf(DynamicRule::Homogeneous, T));
  ref.setKept(0, {false, true, true, true, false});
  std::vector<DynTrace> tr;
  const auto px = ref.frame(frameOf(ok, T), {true, false, false, false}, DynFrameKind::Follow, &tr);
  EXPECT_EQ(px[0].flags & kTrimFlagViolation, 0u);
  EXPECT_EQ(px[0].pick, 1u);
  // Component homogeneity: the class changes only behind current fragments.
  for (size_t g = 1; g < tr[0].inCur.size(); ++g)
    if (tr[0].inCur[g] != tr[0].inCur[g - 1]) EXPECT_TRUE(tr[0].behindCurrent[g]) << g;
}

TEST(DynRules, CsgCombinesTheSurfacesClassesByTheLogicOp) {
  // Alg. 8.14: two surfaces, each with its own reference classes; at every gap the pixel's
  // class is A op B of the classes each would have alone.
  std::mt19937 rng(31);
  for (int it = 0; it < 300; ++it) {
    RandomPixel a = randomPixel(rng, 8), b = randomPixel(rng, 8);
    // Merge: B's fragments become objects 2 / 3, primitive ids after A's 16.
    ReferenceFrame f = a.frame;
    for (FragmentWords w : b.frame.fragments) {
      w[2] += 16;
      w[3] += 2u << 8;
      f.fragments.push_back(w);
    }
    std::sort(f.fragments.begin(), f.fragments.end(), fragmentLess);
    f.begin = {0, static_cast<uint32_t>(f.fragments.size())};
    std::vector<bool> classesA, classesB;
    for (size_t k = 0; k <= refGroupsOf(a, 8); ++k) classesA.push_back(rng() % 2 == 0);
    for (size_t k = 0; k <= refGroupsOf(b, 8); ++k) classesB.push_back(rng() % 2 == 0);
    std::vector<bool> moved = a.moved;
    moved.insert(moved.end(), b.moved.begin(), b.moved.end());
    for (DynCsg op : {DynCsg::Union, DynCsg::Intersection, DynCsg::Difference}) {
      DynTrimSetup s = setupOf(DynamicRule::Confluent, 8);
      s.surfaces = 2;
      s.csg = op;
      s.triangles2 = 8;
      s.primitiveBase2[0] = 16;
      s.primitiveBase2[1] = 24;
      DynTrimReference both(1, 1, s), onlyA(1, 1, setupOf(DynamicRule::Confluent, 8)),
          onlyB(1, 1, setupOf(DynamicRule::Confluent, 8));
      both.setKept(0, classesA, 0);
      both.setKept(0, classesB, 1);
      onlyA.setKept(0, classesA);
      onlyB.setKept(0, classesB);
      std::vector<DynTrace> tab, ta, tb;
      const auto px = both.frame(f, moved, DynFrameKind::Follow, &tab);
      onlyA.frame(a.frame, a.moved, DynFrameKind::Follow, &ta);
      onlyB.frame(b.frame, b.moved, DynFrameKind::Follow, &tb);
      ASSERT_EQ(px[0].flags & kTrimFlagOverflow, 0u);
      // Walk A's and B's own gap sequences alongside the merged one by depth.
      std::vector<std::pair<uint32_t, int>> events;  // (depth bits, 0 = A / 1 = B) of each group
      auto groups = [](const ReferenceFrame& r) {
        std::vector<uint32_t> d;
        for (const auto& w : r.fragments)
          if (d.empty() || d.back() != w[0]) d.push_back(w[0]);
        return d;
      };
      const auto da = groups(a.frame), db = groups(b.frame), dm = groups(f);
      ASSERT_EQ(tab[0].inCur.size(), dm.size() + 1);
      for (size_t g = 0; g <= dm.size(); ++g) {
        // The classes of A and B in front of merged gap g: the gaps of each behind the same depths.
        const uint32_t depth = g == 0 ? 0u : dm[g - 1];
        size_t ga = 0, gb = 0;
        while (ga < da.size() && g > 0 && da[ga] <= depth) ++ga;
        while (gb < db.size() && g > 0 && db[gb] <= depth) ++gb;
        const bool ia = ta[0].inCur[ga], ib = tb[0].inCur[gb];
        const bool want = op == DynCsg::Union ? (ia || ib) : op == DynCsg::Intersection ? (ia && ib) : (ia && !ib);
        EXPECT_EQ(tab[0].inCur[g], want) << dynCsgName(op) << " gap " << g;
      }
    }
  }
}

TEST(DynRules, BookkeepingMismatchAndTooManyLayersAreFlagged) {
  const uint32_t T = 2;
  std::vector<Frag> fs = {{0.3f, 0, 0, true}, {0.3f, 1, 0, true}, {0.6f, 0, 1, false}, {0.6f, 1, 1, false}};
  DynTrimReference ref(1, 1, setupOf(DynamicRule::Confluent, T));
  ref.setKept(0, {false, true});  // one group short of the two S_r has here
  EXPECT_NE(ref.frame(frameOf(fs, T), {false, false}, DynFrameKind::Follow)[0].flags & kTrimFlagOverflow, 0u);
  // 130 layers: more than the 4 x 32 bits hold; the first frame works, its vector is not kept.
  std::vector<Frag> deep;
  for (uint32_t t = 0; t < 130; ++t) deep.push_back({0.1f + 0.8f * float(t) / 130.0f, 0, t, t % 2 == 0});
  for (uint32_t t = 0; t < 130; ++t) deep.push_back({0.1f + 0.8f * float(t) / 130.0f, 1, t, t % 2 == 0});
  DynTrimReference d(1, 1, setupOf(DynamicRule::Confluent, 130));
  const auto first = d.frame(frameOf(deep, 130), std::vector<bool>(130, false), DynFrameKind::First);
  EXPECT_EQ(first[0].flags & kTrimFlagOverflow, 0u);
  EXPECT_FALSE(d.keptValid(0));
  EXPECT_NE(
      d.frame(frameOf(deep, 130), std::vector<bool>(130, false), DynFrameKind::Follow)[0].flags & kTrimFlagOverflow,
      0u);
}

// The temporal-coherence measure (passes/trim/dyn_render.h, coherenceFlips): steady = the
// previous pick is unmoved geometry (an unmoved triangle, or a cap whose bracketing triangles
// did not move); a flip = the pick changed to something that is not moving geometry.
TEST(DynRules, CoherenceCountsFlipsAwayFromMovingGeometryOnly) {
  const std::vector<bool> moved = {false, true, false};  // triangle 2 (id 2) moved
  const uint32_t none = kTrimPickNone, cap = kTrimPickCap;
  // pixel: 0 unmoved -> other unmoved (flip), 1 unmoved -> moved (motion, no flip),
  // 2 moved -> unmoved (not steady), 3 background -> unmoved (not steady), 4 unmoved -> same,
  // 5 unmoved cap -> background (flip), 6 cap bounded by the moved triangle -> unmoved (not
  // steady), 7 unmoved -> cap bounded by the moved triangle (motion, no flip).
  const std::vector<uint32_t> prev = {1, 1, 2, none, 3, cap, cap, 3};
  const std::vector<uint32_t> cur = {3, 2, 1, 1, 3, none, 1, cap};
  const std::vector<std::array<uint32_t, 2>> capPrev = {{0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {1, 3}, {2, 3}, {0, 0}};
  const std::vector<std::array<uint32_t, 2>> capCur = {{0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {1, 3}, {1, 3}, {1, 2}};
  uint64_t steady = 0, flips = 0;
  passes::coherenceFlips(prev, cur, moved, steady, flips, capPrev, capCur);
  EXPECT_EQ(steady, 5u);  // pixels 0, 1, 4, 5, 7
  EXPECT_EQ(flips, 2u);   // pixels 0, 5
  // Without the plane's brackets a cap counts as unmoved: pixel 6 is steady and flips to 1.
  steady = flips = 0;
  passes::coherenceFlips(prev, cur, moved, steady, flips);
  EXPECT_EQ(steady, 6u);
  EXPECT_EQ(flips, 4u);  // pixels 0, 5, 6, 7
}
