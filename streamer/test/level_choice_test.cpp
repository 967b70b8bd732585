#include "texmesh/level_choice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace texmesh {
namespace {

StreamingExtension levels_with_errors(std::initializer_list<double> max_errors) {
  StreamingExtension ext;
  for (double e : max_errors) {
    Level l;
    l.error.max = e;
    ext.levels.push_back(l);
  }
  return ext;
}

TEST(LevelChoice, ProjectsErrorByThePinholeModel) {
  // 90 degrees vertical: the view spans 2 * distance model units over the viewport's height.
  const ViewSetup view{90, 1000, 1};
  EXPECT_NEAR(projected_error_pixels(0.01, 5, view), 0.01 * 1000 / 10, 1e-9);
  // Twice as far, half the pixels.
  EXPECT_NEAR(projected_error_pixels(0.01, 10, view), projected_error_pixels(0.01, 5, view) / 2, 1e-12);
}

TEST(LevelChoice, PicksTheCoarsestLevelUnderTheThreshold) {
  const StreamingExtension ext = levels_with_errors({0.08, 0.02, 0.005, 0});
  const ViewSetup view{90, 1000, 1};
  // At distance 50 one pixel is 0.1 model units: even the coarsest level passes.
  EXPECT_EQ(choose_level(ext, 50, view), 0u);
  // At 5 one pixel is 0.01: level 2 (0.005) is the first under it.
  EXPECT_EQ(choose_level(ext, 5, view), 2u);
  // Very close, only the exact level passes.
  EXPECT_EQ(choose_level(ext, 0.01, view), 3u);
  // A looser threshold moves the choice coarser.
  EXPECT_EQ(choose_level(ext, 5, ViewSetup{90, 1000, 3}), 1u);
}

TEST(LevelChoice, FallsBackToTheFinestWhenNoneIsFineEnough) {
  const StreamingExtension ext = levels_with_errors({0.5, 0.2});
  EXPECT_EQ(choose_level(ext, 0.1, ViewSetup{}), 1u);
}

TEST(LevelChoice, FramingDistanceFitsTheBoundingSphereInTheView) {
  const ViewSetup view{60, 1080, 1};
  const double d = framing_distance({-1, -1, -1}, {1, 1, 1}, view);
  // The sphere of radius sqrt(3) is tangent to the view's half-angle of 30 degrees.
  EXPECT_NEAR(std::sqrt(3.0) / d, std::sin(std::numbers::pi / 6), 1e-12);
}

}  // namespace
}  // namespace texmesh
