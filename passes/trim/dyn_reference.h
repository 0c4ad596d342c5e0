// The CPU reference of trim rendering with dynamic rules (thesis 8.1.1, 8.1.2, Alg.
// 8.11-8.13): walks the exact reference's sorted lists (passes/reference) of a dynamic trim
// frame (S_t = object 0, S_r = object 1, dyn_trim.h) with frame classes computed on the
// host (movedTriangles), and keeps its own per-pixel classification of the reference frame's
// gaps across frames. It shares no code with shaders/include/trim_dynamic.glsl: the GPU
// resolve of every capture is compared with it pixel by pixel, frame after frame.
#pragma once

#include <cstdint>
#include <vector>

#include "reference/reference.h"
#include "trim/dyn_trim.h"
#include "trim/trim_reference.h"

namespace strata::passes {

/// One pixel's walk, for the property tests: per gap of the merged list (gap 0: in front of
/// every fragment) w(p, S_t), w(p, S_r), i(p, S_r) of the first surface, i(p, S_t) (with CSG:
/// the combined class), and whether the fragment group in front of it held a current (S_t)
/// fragment.
struct DynTrace {
  std::vector<int> wc, wr;
  std::vector<bool> inRef, inCur, behindCurrent;
};

class DynTrimReference {
 public:
  DynTrimReference(uint32_t width, uint32_t height, const DynTrimSetup& setup);

  /// Classifies frame `kind` from `ref` (its sorted lists) with `moved` (per triangle, true
  /// where frame.class is 1 / 0) and, for First / Reference frames, keeps its classes.
  std::vector<TrimPixel> frame(const ReferenceFrame& ref, const std::vector<bool>& moved, DynFrameKind kind,
                               std::vector<DynTrace>* traces = nullptr);

  /// The kept classes of pixel p's reference gaps of surface s (empty when not trusted).
  const std::vector<bool>& kept(uint32_t p, uint32_t s = 0) const { return kept_[s][p]; }
  bool keptValid(uint32_t p, uint32_t s = 0) const { return valid_[s][p]; }
  /// Seeds pixel p's reference classes (tests: a reference classification chosen freely).
  void setKept(uint32_t p, std::vector<bool> classes, uint32_t s = 0) {
    kept_[s][p] = std::move(classes);
    valid_[s][p] = true;
  }

  uint64_t violations = 0;  // pixels flagged kTrimFlagViolation in the last frame

 private:
  uint32_t width_, height_;
  DynTrimSetup setup_;
  std::vector<std::vector<std::vector<bool>>> kept_;  // per surface, per pixel
  std::vector<std::vector<bool>> valid_;
};

}  // namespace strata::passes
