// The CPU trim reference (passes/trim/trim_reference.h) on its own: fragment lists made by
// ray casting tessellated meshes in double precision, checked against ray casting the
// analytic shapes (a sphere, two overlapping spheres, a cube minus a sphere); the static
// rules' properties of thesis 8.1.1 (Theorem 8.1 and its corollaries) on lists; scene
// syntax for rules, flip, clip and CSG, and its bad input.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "scene/generators.h"
#include "scene/scene.h"
#include "trim/trim_reference.h"

using namespace strata;
using passes::FragmentWords;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Fragment lists of a scene by ray casting its triangles through the pixel centres, in
// double precision: depth as the rasterizer's window z, primitive ids in object order,
// front facing = counter-clockwise seen from the eye. The ray parameter t of the hit is
// kept in the colour word (the walk never reads it).
struct CastFrame {
  passes::ReferenceFrame ref;
  glm::dmat4 invViewProj;
  glm::dvec3 eye;
};

glm::dvec3 rayDir(const CastFrame& c, uint32_t x, uint32_t y, uint32_t w, uint32_t h) {
  const double xn = 2.0 * (x + 0.5) / w - 1.0, yn = 2.0 * (y + 0.5) / h - 1.0;
  glm::dvec4 a = c.invViewProj * glm::dvec4(xn, yn, 0.0, 1.0), b = c.invViewProj * glm::dvec4(xn, yn, 1.0, 1.0);
  return glm::normalize(glm::dvec3(b) / b.w - glm::dvec3(a) / a.w);
}

CastFrame castScene(const Scene& s, uint32_t w, uint32_t h) {
  CastFrame c;
  const glm::dmat4 vp = glm::dmat4(s.camera.projection(float(w) / float(h)) * s.camera.view());
  c.invViewProj = glm::inverse(vp);
  c.eye = glm::dvec3(s.camera.eye);
  struct Tri {
    glm::dvec3 a, b, c;
    uint32_t prim, object;
  };
  std::vector<Tri> tris;
  uint32_t prim = 1;
  for (uint32_t o = 0; o < s.objects.size(); ++o) {
    const Mesh& m = s.meshes[s.objects[o].mesh];
    const glm::dmat4 M(s.objects[o].transform);
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      auto P = [&](uint32_t i) { return glm::dvec3(M * glm::dvec4(glm::dvec3(m.positions[i]), 1.0)); };
      tris.push_back({P(m.indices[t]), P(m.indices[t + 1]), P(m.indices[t + 2]), prim++, o});
    }
  }
  c.ref.width = w;
  c.ref.height = h;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      c.ref.begin.push_back(static_cast<uint32_t>(c.ref.fragments.size()));
      const glm::dvec3 d = rayDir(c, x, y, w, h);
      std::vector<FragmentWords> list;
      for (const Tri& t : tris) {
        const glm::dvec3 e1 = t.b - t.a, e2 = t.c - t.a, p = glm::cross(d, e2);
        const double det = glm::dot(e1, p);
        if (std::abs(det) < 1e-14) continue;
        const glm::dvec3 s0 = c.eye - t.a;
        const double u = glm::dot(s0, p) / det;
        if (u < 0 || u > 1) continue;
        const glm::dvec3 q = glm::cross(s0, e1);
        const double v = glm::dot(d, q) / det;
        if (v < 0 || u + v > 1) continue;
        const double tt = glm::dot(e2, q) / det;
        if (tt <= 0) continue;
        const glm::dvec4 clip = vp * glm::dvec4(c.eye + tt * d, 1.0);
        const float depth = static_cast<float>(clip.z / clip.w);
        if (depth < 0.0f || depth > 1.0f) continue;
        const bool front = glm::dot(glm::cross(e1, e2), d) < 0.0;
        FragmentWords f{};
        std::memcpy(&f[0], &depth, 4);
        const float tf = static_cast<float>(tt);
        std::memcpy(&f[1], &tf, 4);
        f[2] = t.prim;
        f[3] = (front ? 1u : 0u) | (t.object << 8);
        list.push_back(f);
      }
      std::sort(list.begin(), list.end(), passes::fragmentLess);
      c.ref.fragments.insert(c.ref.fragments.end(), list.begin(), list.end());
    }
  c.ref.begin.push_back(static_cast<uint32_t>(c.ref.fragments.size()));
  return c;
}

// Analytic solids as ray intervals [t0, t1] (sorted, disjoint) in double precision.
using Intervals = std::vector<std::pair<double, double>>;
Intervals sphereIntervals(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r) {
  const glm::dvec3 m = o - c;
  const double b = glm::dot(m, d), q = glm::dot(m, m) - r * r, disc = b * b - q;
  if (disc <= 0) return {};
  const double s = std::sqrt(disc);
  return {{-b - s, -b + s}};
}
Intervals boxIntervals(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi) {
  double t0 = -1e300, t1 = 1e300;
  for (int k = 0; k < 3; ++k) {
    const double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  if (t0 >= t1) return {};
  return {{t0, t1}};
}
// The CSG of two interval lists by sweeping their end points.
Intervals combine(const Intervals& a, const Intervals& b, char op) {
  std::vector<double> ts;
  for (const auto& [x, y] : a) ts.insert(ts.end(), {x, y});
  for (const auto& [x, y] : b) ts.insert(ts.end(), {x, y});
  std::sort(ts.begin(), ts.end());
  auto in = [](const Intervals& l, double t) {
    for (const auto& [x, y] : l)
      if (t > x && t < y) return true;
    return false;
  };
  Intervals out;
  for (size_t i = 0; i + 1 < ts.size(); ++i) {
    const double mid = 0.5 * (ts[i] + ts[i + 1]);
    const bool ia = in(a, mid), ib = in(b, mid);
    const bool v = op == '|' ? (ia || ib) : op == '&' ? (ia && ib) : (ia && !ib);
    if (!v) continue;
    if (!out.empty() && out.back().second == ts[i])
      out.back().second = ts[i + 1];
    else
      out.emplace_back(ts[i], ts[i + 1]);
  }
  return out;
}

// Runs the reference over the cast frame and compares every pixel with the analytic shape
// `solid(origin, dir, grow)` (grow scales the shapes by 1 + grow): the picked fragment's t
// with the nearest end of the solid's intervals, the background where the ray misses it.
// Pixels whose answer changes when the shapes grow or shrink by 3 % (silhouettes, the
// tessellation's reach) are not compared; at least `minCompared` pixels must be.
void expectMatchesAnalytic(const Scene& scene, const passes::TrimSetup& setup,
                           const std::function<Intervals(const glm::dvec3&, const glm::dvec3&, double)>& solid,
                           uint32_t minCompared, uint32_t minHits = 250) {
  const uint32_t W = 72, H = 54;
  const CastFrame cf = castScene(scene, W, H);
  uint32_t compared = 0, hits = 0;
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      const glm::dvec3 d = rayDir(cf, x, y, W, H);
      auto nearest = [&](double g) -> std::optional<double> {
        const Intervals iv = solid(cf.eye, d, g);
        for (const auto& [t0, t1] : iv)
          if (t1 > 0) return t0 > 0 ? t0 : t1;
        return std::nullopt;
      };
      const auto exact = nearest(0.0), grown = nearest(0.03), shrunk = nearest(-0.03);
      if (exact.has_value() != grown.has_value() || exact.has_value() != shrunk.has_value()) continue;
      if (exact && (std::abs(*grown - *exact) > 0.2 || std::abs(*shrunk - *exact) > 0.2)) continue;
      const uint32_t p = y * W + x;
      const FragmentWords* f = cf.ref.fragments.data() + cf.ref.begin[p];
      const passes::TrimPixel r = passes::trimPixel(f, cf.ref.count(p), setup, x, y);
      ++compared;
      EXPECT_EQ(r.flags & kTrimFlagOpen, 0u) << "pixel " << x << "," << y;
      if (!exact) {
        EXPECT_EQ(r.pick, kTrimPickNone) << "pixel " << x << "," << y;
        continue;
      }
      ++hits;
      ASSERT_GE(r.pickIndex, 0) << "pixel " << x << "," << y << " misses the solid at t = " << *exact;
      float t;
      std::memcpy(&t, &f[r.pickIndex][1], 4);
      EXPECT_NEAR(t, *exact, 0.03) << "pixel " << x << "," << y;
    }
  EXPECT_GE(compared, minCompared);
  EXPECT_GE(hits, minHits);
}

Scene sceneOf(std::vector<std::pair<Mesh, glm::mat4>> parts, glm::vec3 eye) {
  Scene s;
  s.source = "<test>";
  for (size_t i = 0; i < parts.size(); ++i) {
    s.meshes.push_back(parts[i].first);
    s.objects.push_back(SceneObject{"o" + std::to_string(i), static_cast<uint32_t>(i), parts[i].second});
  }
  s.camera.eye = eye;
  s.camera.target = glm::vec3(0.0f);
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 20.0f;
  return s;
}

passes::TrimSetup setupOf(const Scene& s, TrimMode mode, TrimRule rule) {
  passes::TrimSetup t;
  t.program = trimProgramOf(s, mode, rule);
  return t;
}

}  // namespace

TEST(TrimReference, SphereMatchesAnalytic) {
  const Scene s = sceneOf({{makeSphere(48, 24), glm::mat4(1.0f)}}, {0.5f, 0.8f, 4.0f});
  for (TrimRule rule : {TrimRule::Parity, TrimRule::Positive, TrimRule::Border})
    expectMatchesAnalytic(
        s, setupOf(s, TrimMode::Trim, rule),
        [](const glm::dvec3& o, const glm::dvec3& d, double g) {
          return sphereIntervals(o, d, {0, 0, 0}, 1 + g);
        },
        1500);
}

TEST(TrimReference, TwoOverlappingSpheresCsgMatchesAnalytic) {
  const glm::mat4 a = glm::translate(glm::mat4(1.0f), {-0.45f, 0.0f, 0.0f});
  const glm::mat4 b = glm::translate(glm::mat4(1.0f), {0.45f, 0.1f, 0.0f});
  Scene s = sceneOf({{makeSphere(48, 24), a}, {makeSphere(48, 24), b}}, {0.3f, 1.5f, 4.5f});
  for (char op : {'|', '&', '-'}) {
    CsgExpr e;
    e.op = op == '|' ? CsgExpr::Op::Union : op == '&' ? CsgExpr::Op::Intersection : CsgExpr::Op::Difference;
    e.children = {CsgExpr{CsgExpr::Op::Object, 0, {}}, CsgExpr{CsgExpr::Op::Object, 1, {}}};
    s.csg = e;
    expectMatchesAnalytic(
        s, setupOf(s, TrimMode::Csg, TrimRule::Parity),
        [op](const glm::dvec3& o, const glm::dvec3& d, double g) {
          return combine(sphereIntervals(o, d, {-0.45, 0, 0}, 1 + g), sphereIntervals(o, d, {0.45, 0.1, 0}, 1 + g), op);
        },
        1000, op == '&' ? 150 : 250);
  }
  // The plain trim of the two (w summed) under the positive rule is their union too.
  s.csg.reset();
  expectMatchesAnalytic(
      s, setupOf(s, TrimMode::Trim, TrimRule::Positive),
      [](const glm::dvec3& o, const glm::dvec3& d, double g) {
        return combine(sphereIntervals(o, d, {-0.45, 0, 0}, 1 + g), sphereIntervals(o, d, {0.45, 0.1, 0}, 1 + g), '|');
      },
      1000);
}

TEST(TrimReference, CubeMinusSphereMatchesAnalytic) {
  const glm::mat4 sph = glm::scale(glm::translate(glm::mat4(1.0f), {0.7f, 0.7f, 0.7f}), glm::vec3(0.9f));
  Scene s = sceneOf({{makeCube(), glm::mat4(1.0f)}, {makeSphere(64, 32), sph}}, {2.5f, 3.0f, 4.0f});
  CsgExpr e{CsgExpr::Op::Difference, 0, {CsgExpr{CsgExpr::Op::Object, 0, {}}, CsgExpr{CsgExpr::Op::Object, 1, {}}}};
  s.csg = e;
  expectMatchesAnalytic(
      s, setupOf(s, TrimMode::Csg, TrimRule::Parity),
      [](const glm::dvec3& o, const glm::dvec3& d, double g) {
        return combine(boxIntervals(o, d, glm::dvec3(-1 - g), glm::dvec3(1 + g)),
                       sphereIntervals(o, d, {0.7, 0.7, 0.7}, 0.9 * (1 - g)), '-');
      },
      1000);
}

TEST(TrimReference, ClipAndCapMatchAnalytic) {
  // A sphere cut by the plane z = 0.3 (normal +z: the near half towards the eye is cut).
  Scene s = sceneOf({{makeSphere(48, 24), glm::mat4(1.0f)}}, {0.4f, 0.6f, 4.0f});
  for (bool cap : {false, true}) {
    passes::TrimSetup t = setupOf(s, TrimMode::Trim, TrimRule::Parity);
    const glm::mat4 vp = s.camera.projection(72.0f / 54.0f) * s.camera.view();
    t.clip = clipDepthOf(ClipPlane{{0, 0, 0.3f}, {0, 0, 1}, cap}, vp, 72, 54, "<test>");
    ASSERT_EQ(t.clip.mode, ClipDepth::Mode::Near);
    const CastFrame cf = castScene(s, 72, 54);
    uint32_t caps = 0, compared = 0;
    for (uint32_t y = 0; y < 54; ++y)
      for (uint32_t x = 0; x < 72; ++x) {
        const glm::dvec3 d = rayDir(cf, x, y, 72, 54);
        const glm::dvec3 o = cf.eye;
        const double tp = (0.3 - o.z) / d.z;  // the ray meets the plane
        auto iv = [&](double g) { return sphereIntervals(o, d, {0, 0, 0}, 1 + g); };
        const Intervals e = iv(0), big = iv(0.03), small = iv(-0.03);
        if (e.empty() != big.empty() || e.empty() != small.empty()) continue;
        // Expected: inside the sphere at the plane -> cap (or the far wall); else the front
        // if it lies behind the plane, else the far wall if behind the plane, else nothing.
        std::optional<double> want;
        bool wantCap = false;
        if (!e.empty()) {
          const auto [t0, t1] = e[0];
          if (std::abs(t0 - tp) < 0.08 || std::abs(t1 - tp) < 0.08) continue;  // near the cut's rim
          if (t0 < tp && tp < t1) {
            if (cap)
              wantCap = true;
            else
              want = t1;
          } else if (t0 > tp) {
            want = t0;
          }
        }
        const uint32_t p = y * 72 + x;
        const FragmentWords* f = cf.ref.fragments.data() + cf.ref.begin[p];
        const passes::TrimPixel r = passes::trimPixel(f, cf.ref.count(p), t, x, y);
        ++compared;
        if (wantCap) {
          EXPECT_EQ(r.pick, kTrimPickCap) << x << "," << y;
          ++caps;
        } else if (!want) {
          EXPECT_EQ(r.pick, kTrimPickNone) << x << "," << y;
        } else {
          ASSERT_GE(r.pickIndex, 0) << x << "," << y;
          float tt;
          std::memcpy(&tt, &f[r.pickIndex][1], 4);
          EXPECT_NEAR(tt, *want, 0.03) << x << "," << y;
        }
      }
    EXPECT_GT(compared, 1500u);
    if (cap) EXPECT_GT(caps, 200u);
  }
}

namespace {
// A ray's sorted list from w steps: +1 = front facing, -1 = back facing; object 0, prim i+1.
std::vector<FragmentWords> listOf(const std::vector<int>& steps) {
  std::vector<FragmentWords> l;
  for (size_t i = 0; i < steps.size(); ++i) {
    const float d = 0.1f + 0.01f * static_cast<float>(i);
    FragmentWords f{};
    std::memcpy(&f[0], &d, 4);
    f[2] = static_cast<uint32_t>(i + 1);
    f[3] = steps[i] > 0 ? 1u : 0u;
    l.push_back(f);
  }
  return l;
}
passes::TrimSetup singleSetup(TrimRule rule) {
  passes::TrimSetup t;
  t.program.mode = TrimMode::Trim;
  t.program.operandOfObject = {0};
  t.program.operandRule = {rule};
  t.program.operandObject = {0};
  t.program.code = {trimInstruction(CsgExpr::Op::Object, 0, 0)};
  return t;
}
// Which fragments of the list are part of the trim (their two sides classify differently).
std::vector<bool> trimOf(const std::vector<FragmentWords>& l, TrimRule rule) {
  // The walk stops at the first boundary; classify every gap from the w it would have.
  std::vector<bool> in;
  int w = 0;
  in.push_back(staticRuleInside(0, rule));
  for (const auto& f : l) in.push_back(staticRuleInside(w += (f[3] & 1u) ? 1 : -1, rule));
  std::vector<bool> t;
  for (size_t i = 0; i < l.size(); ++i) t.push_back(in[i] != in[i + 1]);
  // The walk's pick is the first of them.
  const auto first = std::find(t.begin(), t.end(), true);
  const passes::TrimPixel r = passes::trimPixel(l.data(), static_cast<uint32_t>(l.size()), singleSetup(rule), 0, 0);
  EXPECT_EQ(r.pickIndex, first == t.end() ? -1 : static_cast<int>(first - t.begin()));
  return t;
}
// All closed lists (w returns to 0) of up to 8 steps.
std::vector<std::vector<int>> closedLists() {
  std::vector<std::vector<int>> out;
  for (int n = 2; n <= 8; n += 2)
    for (uint32_t bits = 0; bits < (1u << n); ++bits) {
      std::vector<int> s;
      int w = 0;
      for (int i = 0; i < n; ++i) w += (s.emplace_back((bits >> i & 1) ? 1 : -1));
      if (w == 0) out.push_back(s);
    }
  return out;
}
}  // namespace

TEST(TrimRules, AlternatingBorderTheorem81AndCorollaries) {
  for (const auto& steps : closedLists()) {
    const auto l = listOf(steps);
    const auto t = trimOf(l, TrimRule::Border);
    // Reversing the orientation gives the complement of the trim (8.1.1, property 2).
    std::vector<int> rev(steps);
    for (int& s : rev) s = -s;
    const auto tr = trimOf(listOf(rev), TrimRule::Border);
    for (size_t i = 0; i < t.size(); ++i) EXPECT_NE(t[i], tr[i]);
    // Two enclosing boxes of the same orientation (w + 2) give the complement of the solid.
    // Every gap between the boxes classifies the other way.
    int w = 0, wb = 2;
    for (size_t i = 0; i < steps.size(); ++i) {
      EXPECT_NE(staticRuleInside(w, TrimRule::Border), staticRuleInside(wb, TrimRule::Border));
      w += steps[i];
      wb += steps[i];
    }
    // Parity is orientation invariant.
    EXPECT_EQ(trimOf(l, TrimRule::Parity), trimOf(listOf(rev), TrimRule::Parity));
  }
  // Theorem 8.1: a face crossed by another surface changes its w by one on either side of
  // the crossing edge; under the alternating border its classification flips.
  for (int w = -8; w <= 8; ++w)
    for (int facing : {1, -1}) {
      auto inTrim = [&](int before) {
        return staticRuleInside(before, TrimRule::Border) != staticRuleInside(before + facing, TrimRule::Border);
      };
      EXPECT_NE(inTrim(w), inTrim(w + 1)) << "w " << w;
      EXPECT_NE(inTrim(w), inTrim(w - 1)) << "w " << w;
    }
}

TEST(TrimRules, NoSelfCrossingAllRulesGiveThePlainSolid) {
  // Nested and disjoint closed surfaces without crossings: w in {0, 1} along every ray for
  // outward orientation, so the three rules agree with the solid (w = 1 inside).
  for (const auto& steps : closedLists()) {
    int w = 0;
    bool simple = true;
    for (int s : steps) simple = simple && (w += s) >= 0 && w <= 1;
    if (!simple) continue;
    const auto l = listOf(steps);
    const auto p = trimOf(l, TrimRule::Parity);
    EXPECT_EQ(p, trimOf(l, TrimRule::Positive));
    EXPECT_EQ(p, trimOf(l, TrimRule::Border));
    for (bool b : p) EXPECT_TRUE(b);  // every face is part of the solid's boundary
  }
}

TEST(TrimRules, StaticRuleValues) {
  // 8.1.1: parity w odd; positive w >= 1; alternating border ceil(w/2) odd = w mod 4 in {1, 2}.
  for (int w = -9; w <= 9; ++w) {
    EXPECT_EQ(staticRuleInside(w, TrimRule::Parity), std::abs(w) % 2 == 1);
    EXPECT_EQ(staticRuleInside(w, TrimRule::Positive), w >= 1);
    EXPECT_EQ(staticRuleInside(w, TrimRule::Border), ((w % 4) + 4) % 4 == 1 || ((w % 4) + 4) % 4 == 2) << w;
  }
}

TEST(TrimScene, FieldsParseAndOldScenesLoadUnchanged) {
  const std::string text = R"({"meshes": {"s": {"generator": "sphere"}, "c": {"generator": "cube"}},
    "objects": [{"name": "a", "mesh": "c", "rule": "border"}, {"name": "b", "mesh": "s", "flip": true},
                {"name": "c", "mesh": "s", "translate": [1, 0, 0]}],
    "rule": "positive", "clip": {"point": [0, 0, 0.2], "normal": [0, 0, 1], "cap": true},
    "csg_define": {"bc": ["|", "b", "c"]}, "csg": ["-", "a", "bc"]})";
  const Scene s = parseScene(text, "t.json", ".");
  EXPECT_EQ(s.rule, TrimRule::Positive);
  ASSERT_TRUE(s.objects[0].rule.has_value());
  EXPECT_EQ(*s.objects[0].rule, TrimRule::Border);
  EXPECT_TRUE(s.objects[1].flip);
  EXPECT_NE(s.objects[1].mesh, s.objects[2].mesh);  // the flipped copy
  const Mesh& f = s.meshes[s.objects[1].mesh];
  const Mesh& g = s.meshes[s.objects[2].mesh];
  EXPECT_EQ(f.indices[1], g.indices[2]);
  EXPECT_EQ(f.normals[5], -g.normals[5]);
  ASSERT_TRUE(s.clip.has_value());
  EXPECT_TRUE(s.clip->cap);
  ASSERT_TRUE(s.csg.has_value());
  const TrimProgram p = trimProgramOf(s, TrimMode::Csg);
  EXPECT_EQ(p.operandRule.size(), 3u);
  EXPECT_EQ(p.operandRule[0], TrimRule::Border);
  EXPECT_EQ(p.operandRule[1], TrimRule::Positive);
  EXPECT_EQ(p.code.size(), 5u);  // a b c | -
  const Scene old = builtinScene("default");
  EXPECT_FALSE(old.csg.has_value());
  EXPECT_FALSE(old.clip.has_value());
  EXPECT_EQ(old.rule, TrimRule::Parity);
}

TEST(TrimScene, BadInputNamesTheFileAndTheProblem) {
  const std::string head = R"({"meshes": {"s": {"generator": "sphere"}}, "objects": [{"name": "a", "mesh": "s"},
    {"name": "b", "mesh": "s"}], )";
  auto err = [&](const std::string& tail) { return errorOf([&] { parseScene(head + tail + "}", "bad.json", "."); }); };
  EXPECT_NE(err(R"("csg": ["-", "a", "zz"])").find("bad.json: csg[2]: unknown object 'zz'"), std::string::npos)
      << err(R"("csg": ["-", "a", "zz"])");
  EXPECT_NE(err(R"("csg_define": {"x": ["|", "a", "y"], "y": ["&", "b", "x"]}, "csg": ["-", "a", "x"])")
                .find("cycle in csg_define: x -> y -> x"),
            std::string::npos);
  EXPECT_NE(err(R"("csg": ["|", "a"])").find("bad.json: csg:"), std::string::npos);
  EXPECT_NE(err(R"("csg": ["^", "a", "b"])").find("unknown CSG operator '^'"), std::string::npos);
  EXPECT_NE(err(R"("clip": {"point": [0, 0, 0], "normal": [0, 0, 0]})")
                .find("bad.json: clip.normal: the clip plane's normal is zero"),
            std::string::npos);
  EXPECT_NE(err(R"("rule": "even-odd")").find("bad.json: rule: unknown trim rule 'even-odd'"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              parseScene(R"({"meshes": {"s": {"generator": "sphere"}}, "objects": [{"mesh": "s", "flip": 1}]})",
                         "bad.json", ".");
            }).find("bad.json: objects[0].flip: expected true or false"),
            std::string::npos);
  Scene s = parseScene(head + R"("name": "x"})", "ok.json", ".");
  EXPECT_NE(errorOf([&] { trimProgramOf(s, TrimMode::Csg); }).find("ok.json: csg: the scene has no 'csg'"),
            std::string::npos);
}
