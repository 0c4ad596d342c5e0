#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/obj.h"

using strata::InputError;
using strata::parseObj;

TEST(Obj, ParsesQuadAsTwoTriangles) {
  auto m = parseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "quad.obj");
  EXPECT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.indices.size(), 6u);
  EXPECT_EQ(m.indices[3], 0u);
  EXPECT_EQ(m.indices[5], 3u);
}

TEST(Obj, NegativeAndSlashedIndices) {
  auto m = parseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nvn 0 0 1\nf -3/1/1 -2//1 -1\n", "neg.obj");
  ASSERT_EQ(m.indices.size(), 3u);
  EXPECT_EQ(m.indices[0], 0u);
  EXPECT_EQ(m.indices[2], 2u);
}

static std::string errorOf(const std::string& text) {
  try {
    parseObj(text, "bad.obj");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Obj, RejectsBadInputWithFileAndLine) {
  EXPECT_NE(errorOf("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n").find("bad.obj:4: face index 9 out of range"),
            std::string::npos);
  EXPECT_NE(errorOf("v 0 0 nan\nv 1 0 0\nv 1 1 0\nf 1 2 3\n").find("bad.obj:1"), std::string::npos);
  EXPECT_NE(errorOf("v 0 0 inf\n").find("non-finite"), std::string::npos);
  EXPECT_NE(errorOf("v 0 0 x\n").find("malformed number"), std::string::npos);
  EXPECT_NE(errorOf("v 0 0\n").find("fewer than 3"), std::string::npos);
  EXPECT_NE(errorOf("").find("no vertices"), std::string::npos);
  EXPECT_NE(errorOf("v 0 0 0\nv 1 0 0\nv 1 1 0\n").find("no faces"), std::string::npos);
  EXPECT_NE(errorOf("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\n").find("fewer than 3 vertices"), std::string::npos);
}

TEST(Obj, MissingFileIsNamed) {
  try {
    strata::loadObj("/nonexistent/x.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/x.obj");
  }
}
