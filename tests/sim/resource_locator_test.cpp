#include "pats/sim/resource_locator.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

TEST(ResourceLocator, FindsEveryShippedScene) {
  const auto names = sceneNames();
  ASSERT_EQ(names.size(), 3U);
  for (const auto& name : names) {
    const auto path = scenePath(name);
    EXPECT_TRUE(std::filesystem::is_regular_file(path)) << path;
    EXPECT_EQ(path.filename(), name + ".xml");
  }
}

TEST(ResourceLocator, UnknownSceneIsAnError) { EXPECT_THROW(scenePath("kitchen"), SimError); }

TEST(ResourceLocator, EnvironmentOverrideWins) {
  const auto source = std::filesystem::path(PATS_SOURCE_DIR) / "resources";
  ::setenv(kResourceDirEnv, source.c_str(), 1);
  EXPECT_EQ(resourceDir(), source);
  // An override without sim/ inside is skipped, not trusted.
  ::setenv(kResourceDirEnv, "/nonexistent/pats", 1);
  EXPECT_TRUE(std::filesystem::is_directory(resourceDir() / "sim"));
  ::unsetenv(kResourceDirEnv);
}

}  // namespace
}  // namespace pats::sim
