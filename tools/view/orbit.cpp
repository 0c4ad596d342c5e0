#include "orbit.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace strata::view {

void Orbit::reset(const Camera& start) {
  camera_ = start;
  const glm::dvec3 d = glm::dvec3(start.eye) - glm::dvec3(start.target);
  distance_ = glm::length(d);
  yaw_ = std::atan2(d.x, d.z);
  pitch_ = std::asin(std::clamp(d.y / distance_, -1.0, 1.0));
}

void Orbit::update() {
  const glm::dvec3 dir(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), std::cos(pitch_) * std::cos(yaw_));
  camera_.eye = glm::vec3(glm::dvec3(camera_.target) + dir * distance_);
}

void Orbit::orbit(double dx, double dy) {
  yaw_ -= dx * kRadiansPerPixel;
  // Stay off the poles, where the up vector and the view direction meet.
  pitch_ = std::clamp(pitch_ + dy * kRadiansPerPixel, -1.5, 1.5);
  update();
}

void Orbit::pan(double dx, double dy, double viewportHeight) {
  if (viewportHeight <= 0) return;
  const glm::dvec3 forward = glm::normalize(glm::dvec3(camera_.target) - glm::dvec3(camera_.eye));
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(camera_.up)));
  const glm::dvec3 up = glm::cross(right, forward);
  const double visible = 2.0 * distance_ * std::tan(glm::radians(static_cast<double>(camera_.fovyDegrees)) * 0.5);
  const double s = visible / viewportHeight;
  camera_.target = glm::vec3(glm::dvec3(camera_.target) + (-dx * right + dy * up) * s);
  update();
}

void Orbit::zoom(double steps) {
  distance_ = std::max(distance_ * std::pow(kZoomPerStep, steps), 1e-4);
  update();
}

}  // namespace strata::view
