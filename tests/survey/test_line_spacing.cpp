// The spacing of a survey's parallel lines, which sets how far completion looks for an apex's
// corroboration.

#include <gtest/gtest.h>

#include <cmath>

#include "gprmap/survey/line_spacing.h"

namespace gprmap::survey {
namespace {

PlanSegment segment(double x0, double y0, double x1, double y1) {
  return {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
}

TEST(LineSpacing, AGridsSpacingIsTheDistanceBetweenNeighbouringLines) {
  // Four lines along x 0.4 m apart, walked back and forth (as the street-crossing plan).
  const std::vector<PlanSegment> zigzag = {segment(0.3, 0.4, 2.9, 0.4), segment(2.9, 0.8, 0.3, 0.8),
                                           segment(0.3, 1.2, 2.9, 1.2),
                                           segment(2.9, 1.6, 0.3, 1.6)};
  ASSERT_TRUE(parallelLineSpacing_m(zigzag));
  EXPECT_NEAR(*parallelLineSpacing_m(zigzag), 0.4, 1e-9);
  // A grid in both directions, 0.25 m along x and 0.5 m along y: the median of the lines' own.
  std::vector<PlanSegment> grid;
  for (int i = 0; i < 5; ++i) grid.push_back(segment(0.0, 0.25 * i, 3.0, 0.25 * i));
  for (int i = 0; i < 3; ++i) grid.push_back(segment(0.5 * i, 0.0, 0.5 * i, 1.0));
  EXPECT_NEAR(*parallelLineSpacing_m(grid), 0.25, 1e-9);
  // Slightly skewed neighbours (within 20 degrees) still count; the distance is taken at the
  // middle of their overlap.
  EXPECT_NEAR(*parallelLineSpacing_m({segment(0, 0, 2, 0), segment(0, 0.3, 2, 0.5)}), 0.4, 1e-9);
}

TEST(LineSpacing, NoParallelOverlappingLinesNoSpacing) {
  EXPECT_FALSE(parallelLineSpacing_m({}));
  EXPECT_FALSE(parallelLineSpacing_m({segment(0, 0, 3, 0)}));
  EXPECT_FALSE(parallelLineSpacing_m({segment(0, 0, 3, 0), segment(1, -1, 1, 2)}));  // a cross
  EXPECT_FALSE(
      parallelLineSpacing_m({segment(0, 0, 1, 0), segment(2, 0.5, 3, 0.5)}));       // no overlap
  EXPECT_FALSE(parallelLineSpacing_m({segment(0, 0, 1, 0), segment(0, 0, 1, 0)}));  // the same line
  const double nan = std::nan("");
  EXPECT_FALSE(parallelLineSpacing_m({segment(0, 0, nan, 0), segment(0, 1, 1, 1)}));
}

}  // namespace
}  // namespace gprmap::survey
