// GPU-free tests of strata-view's camera control, its script parser and the camera spec
// that carries the viewer's camera to vkbench.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "orbit.h"
#include "scene/camera_spec.h"
#include "script.h"

using namespace strata;
using namespace strata::view;

TEST(ViewOrbit, UntouchedIsTheSceneCameraAndOrbitKeepsTheDistance) {
  Camera c;
  c.eye = {1.0f, 2.0f, 3.0f};
  c.target = {0.5f, -0.25f, 0.0f};
  Orbit o(c);
  EXPECT_EQ(o.camera().eye, c.eye);  // bit for bit: an untouched view is the scene's
  const float d0 = glm::length(c.eye - c.target);
  o.orbit(40, -25);
  EXPECT_NE(o.camera().eye, c.eye);
  EXPECT_NEAR(glm::length(o.camera().eye - o.camera().target), d0, 1e-5f);
  EXPECT_EQ(o.camera().target, c.target);
  o.orbit(-40, 25);  // and back
  EXPECT_NEAR(o.camera().eye.x, c.eye.x, 1e-5f);
  EXPECT_NEAR(o.camera().eye.y, c.eye.y, 1e-5f);
  EXPECT_NEAR(o.camera().eye.z, c.eye.z, 1e-5f);
  o.zoom(2);
  EXPECT_NEAR(glm::length(o.camera().eye - o.camera().target), d0 * 0.81f, 1e-4f);
  const glm::vec3 t0 = o.camera().target, e0 = o.camera().eye;
  o.pan(10, 0, 100);
  EXPECT_NEAR(glm::length((o.camera().target - t0) - (o.camera().eye - e0)), 0.0f, 1e-5f);  // both move
  EXPECT_GT(glm::length(o.camera().target - t0), 0.0f);
  o.orbit(0, 1e6);  // clamped off the pole
  EXPECT_LT(std::abs(glm::normalize(o.camera().eye - o.camera().target).y), 1.0f);
}

TEST(ViewCameraSpec, RoundTripIsExactAndBadSpecsNameTheProblem) {
  Camera c;
  c.eye = {0.1f, 1.0f / 3.0f, -7.123456789f};
  c.target = {1e-7f, 2.5f, 3.0f};
  c.up = {0.0f, 1.0f, 0.0f};
  c.fovyDegrees = 37.5f;
  c.nearPlane = 0.0123f;
  c.farPlane = 321.0f;
  const Camera r = parseCameraSpec(cameraToSpec(c), "test");
  EXPECT_EQ(r.eye, c.eye);
  EXPECT_EQ(r.target, c.target);
  EXPECT_EQ(r.up, c.up);
  EXPECT_EQ(r.fovyDegrees, c.fovyDegrees);
  EXPECT_EQ(r.nearPlane, c.nearPlane);
  EXPECT_EQ(r.farPlane, c.farPlane);
  EXPECT_EQ(parseCameraSpec("fovy=30", "t", c).eye, c.eye);  // fields left out are kept
  EXPECT_THROW(parseCameraSpec("eye=1,2", "t"), InputError);
  EXPECT_THROW(parseCameraSpec("eye=1,2,x", "t"), InputError);
  EXPECT_THROW(parseCameraSpec("colour=1", "t"), InputError);
  EXPECT_THROW(parseCameraSpec("near=2;far=1", "t"), InputError);
  EXPECT_THROW(parseCameraSpec("eye=0,0,0;target=0,0,0", "t"), InputError);
  try {
    parseCameraSpec("fovy=nan", "--camera");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--camera"), std::string::npos);
  }
}

TEST(ViewScript, ParsesCommandsAndRejectsBadLinesWithFileAndLine) {
  const auto s =
      parseScript("# a comment\nframes 2\norbit 40 -25  # drag\n\nkey shift+M\nresize 1 1\nclose\n", "s.txt");
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].op, "frames");
  EXPECT_EQ(s[1].args, (std::vector<std::string>{"40", "-25"}));
  EXPECT_EQ(s[1].where, "s.txt:3");
  EXPECT_EQ(s[2].args[0], "shift+M");
  auto message = [](const std::string& text) {
    try {
      parseScript(text, "bad.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("frames 1\nspin 3\n").find("bad.txt:2: unknown command 'spin'"), std::string::npos);
  EXPECT_NE(message("orbit 1\n").find("bad.txt:1: 'orbit' takes 2"), std::string::npos);
  EXPECT_NE(message("frames -1\n").find("not a count"), std::string::npos);
  EXPECT_NE(message("zoom much\n").find("not a number"), std::string::npos);
  EXPECT_THROW(loadScript("/nonexistent/script.txt"), InputError);
}
