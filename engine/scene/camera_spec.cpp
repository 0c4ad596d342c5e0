#include "scene/camera_spec.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <glm/geometric.hpp>

#include "core/error.h"

namespace strata {
namespace {

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return buf;
}

std::string vec(const glm::vec3& v) { return num(v.x) + "," + num(v.y) + "," + num(v.z); }

float parseNumber(const std::string& text, const std::string& field, const std::string& source) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (text.empty() || *end || !std::isfinite(v))
    throw InputError(source, "camera " + field + ": expected a finite number, got '" + text + "'");
  return v;
}

glm::vec3 parseVec(const std::string& text, const std::string& field, const std::string& source) {
  std::stringstream ss(text);
  std::string part;
  glm::vec3 v(0.0f);
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == 3) break;
    v[n++] = parseNumber(part, field, source);
  }
  if (n != 3 || std::getline(ss, part))
    throw InputError(source, "camera " + field + ": expected three numbers x,y,z, got '" + text + "'");
  return v;
}

}  // namespace

std::string cameraToSpec(const Camera& c) {
  return "eye=" + vec(c.eye) + ";target=" + vec(c.target) + ";up=" + vec(c.up) + ";fovy=" + num(c.fovyDegrees) +
         ";near=" + num(c.nearPlane) + ";far=" + num(c.farPlane);
}

Camera parseCameraSpec(const std::string& spec, const std::string& source, const Camera& base) {
  Camera c = base;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ';')) {
    while (!item.empty() && (item.back() == '\n' || item.back() == '\r' || item.back() == ' ')) item.pop_back();
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError(source,
                       "camera: expected key=value, got '" + item + "' (keys: eye, target, up, fovy, near, far)");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "eye")
      c.eye = parseVec(value, key, source);
    else if (key == "target")
      c.target = parseVec(value, key, source);
    else if (key == "up")
      c.up = parseVec(value, key, source);
    else if (key == "fovy")
      c.fovyDegrees = parseNumber(value, key, source);
    else if (key == "near")
      c.nearPlane = parseNumber(value, key, source);
    else if (key == "far")
      c.farPlane = parseNumber(value, key, source);
    else
      throw InputError(source, "camera: unknown key '" + key + "' (keys: eye, target, up, fovy, near, far)");
  }
  if (!(c.fovyDegrees > 1.0f && c.fovyDegrees < 179.0f)) throw InputError(source, "camera fovy: must be in (1, 179)");
  if (!(c.nearPlane > 0.0f && c.farPlane > c.nearPlane)) throw InputError(source, "camera: needs 0 < near < far");
  if (glm::length(c.eye - c.target) == 0.0f) throw InputError(source, "camera: eye and target coincide");
  return c;
}

}  // namespace strata
