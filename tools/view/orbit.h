// The viewer's camera control: orbit (left drag), pan (right or middle drag) and zoom
// (scroll) around the scene camera's target. Until the first move the camera is exactly
// the scene's, so an untouched view equals vkbench's frame of the same scene.
#pragma once

#include "scene/scene.h"

namespace strata::view {

class Orbit {
 public:
  explicit Orbit(const Camera& start) { reset(start); }
  void reset(const Camera& start);
  /// A drag of (dx, dy) pixels: yaw and pitch by kRadiansPerPixel each.
  void orbit(double dx, double dy);
  /// A drag of (dx, dy) pixels moves the target (and the eye) in the view plane, by the
  /// share of the visible height at the target that the drag covers of `viewportHeight`.
  void pan(double dx, double dy, double viewportHeight);
  /// Scroll steps: the distance to the target scaled by kZoomPerStep^steps.
  void zoom(double steps);
  const Camera& camera() const { return camera_; }

  static constexpr double kRadiansPerPixel = 0.01;
  static constexpr double kZoomPerStep = 0.9;

 private:
  void update();
  Camera camera_;
  double yaw_ = 0, pitch_ = 0, distance_ = 1;
};

}  // namespace strata::view
