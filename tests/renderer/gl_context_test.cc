#include "renderer/gl/gl_context.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "renderer/gl/gl_functions.h"

namespace sfsat {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(ParseGlBackendTest, AcceptsKnownNames) {
  ASSERT_TRUE(ParseGlBackend("osmesa").ok());
  EXPECT_EQ(*ParseGlBackend("osmesa"), GlBackend::kOsmesa);
  ASSERT_TRUE(ParseGlBackend("egl").ok());
  EXPECT_EQ(*ParseGlBackend("egl"), GlBackend::kEgl);
  EXPECT_EQ(GlBackendName(GlBackend::kEgl), "egl");
  EXPECT_EQ(GlBackendName(GlBackend::kOsmesa), "osmesa");
}

TEST(ParseGlBackendTest, RejectsUnknownNameWithMessage) {
  const auto backend = ParseGlBackend("vulkan");
  ASSERT_FALSE(backend.ok());
  EXPECT_EQ(backend.message(), "unknown GL backend 'vulkan': expected 'osmesa' or 'egl'");
  EXPECT_FALSE(ParseGlBackend("OSMesa").ok());
}

class GlContextTest : public ::testing::TestWithParam<GlBackend> {};

// On the project's machines both backends must work: no skipping.
TEST_P(GlContextTest, CreatesA45CoreContextOnLlvmpipe) {
  auto context = GlContext::Create(GetParam(), 160, 120);
  ASSERT_TRUE(context.ok()) << context.message();
  GlContext& c = **context;
  EXPECT_EQ(c.backend(), GetParam());
  EXPECT_THAT(c.version(), StartsWith("4.5 (Core Profile)"));
  EXPECT_THAT(c.renderer_name(), HasSubstr("llvmpipe"));
  c.MakeCurrent();
  GLint major = 0, minor = 0;
  c.gl().glGetIntegerv(GL_MAJOR_VERSION, &major);
  c.gl().glGetIntegerv(GL_MINOR_VERSION, &minor);
  EXPECT_EQ(major, 4);
  EXPECT_EQ(minor, 5);
  EXPECT_EQ(c.gl().glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_P(GlContextTest, TwoContextsOfTheSameBackendCoexist) {
  auto a = GlContext::Create(GetParam(), 16, 16);
  auto b = GlContext::Create(GetParam(), 16, 16);
  ASSERT_TRUE(a.ok()) << a.message();
  ASSERT_TRUE(b.ok()) << b.message();
  (*a)->MakeCurrent();
  EXPECT_EQ((*a)->gl().glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  b->reset();
  (*a)->MakeCurrent();
  GLint major = 0;
  (*a)->gl().glGetIntegerv(GL_MAJOR_VERSION, &major);
  EXPECT_EQ(major, 4);
}

TEST_P(GlContextTest, RejectsBadSize) {
  auto context = GlContext::Create(GetParam(), 0, 120);
  ASSERT_FALSE(context.ok());
  EXPECT_THAT(context.message(), HasSubstr("0x120 is outside [1, 16384]"));
}

INSTANTIATE_TEST_SUITE_P(Backends, GlContextTest,
                         ::testing::Values(GlBackend::kOsmesa, GlBackend::kEgl),
                         [](const auto& info) { return GlBackendName(info.param); });

}  // namespace
}  // namespace sfsat
