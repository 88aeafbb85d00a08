// The reference's region and poster size as every reader checks them (reference_format.h).
#include <cmath>

#include <gtest/gtest.h>

#include "vs_nav_common/reference_format.h"

using namespace vs_nav_common;

TEST(ReferenceFormat, TheRegionIsEightFiniteNumbersOrNone) {
  EXPECT_EQ(checkReferenceRegion({}), "");
  EXPECT_EQ(checkReferenceRegion({0, 0, 10, 0, 10, 10, 0, 10}), "");
  EXPECT_NE(checkReferenceRegion({0, 0, 10, 0, 10, 10}).find("got 6"), std::string::npos);
  EXPECT_NE(checkReferenceRegion({0, 0, 10, 0, 10, NAN, 0, 10}), "");
}

TEST(ReferenceFormat, ThePosterSizeIsTwoPositiveLengthsOrNone) {
  EXPECT_EQ(checkPosterSize({}), "");
  EXPECT_EQ(checkPosterSize({0.6, 0.45}), "");
  for (const auto& bad : {std::vector<double>{0.6}, {0.6, 0.0}, {-0.6, 0.45}, {0.6, INFINITY}, {0.6, 0.45, 1.0}})
    EXPECT_NE(checkPosterSize(bad).find("poster_size must be"), std::string::npos);
}

TEST(ReferenceFormat, TheRegionIsAConvexQuadInsideItsImage) {
  EXPECT_EQ(checkRegionInImage({}, 640, 480), "");
  EXPECT_EQ(checkRegionInImage({-0.5, -0.5, 639.5, 0, 639, 479.5, 0, 479}, 640, 480), "");
  EXPECT_NE(checkRegionInImage({0, 0, 700, 0, 700, 400, 0, 400}, 640, 480).find("corner 1"), std::string::npos);
  // TL TR BL BR: a bow tie
  EXPECT_NE(checkRegionInImage({0, 0, 100, 0, 0, 100, 100, 100}, 640, 480).find("not a convex"), std::string::npos);
  EXPECT_NE(checkRegionInImage({0, 0, 100, 0, 200, 0, 0, 100}, 640, 480).find("not a convex"), std::string::npos);
  EXPECT_NE(checkRegionInImage({0, 0, 1}, 640, 480).find("got 3"), std::string::npos);
}
