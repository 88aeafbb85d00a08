// The re-acquisition heading controller (3.27)-(3.29) against hand-computed values, signs included.
#include <gtest/gtest.h>

#include <cmath>

#include "vs_nav_control/reacquisition.h"

using namespace vs_nav_control;

TEST(Reacquisition, HeadingControllerOnTheMassCentre) {
  // (3.28)-(3.29): x_mc = 0.3 (right of the axis) -> Δθ = atan(-0.3): turn right
  const std::vector<Vec2> x{{0.2, -0.1}, {0.4, -0.1}, {0.4, 0.2}, {0.2, 0.2}};
  EXPECT_NEAR(targetBearing(x), std::atan(-0.3), 1e-12);
  EXPECT_NEAR(reacquisitionOmega(x, 0.8), 0.8 * std::atan(-0.3), 1e-12);
  EXPECT_LT(reacquisitionOmega(x, 0.8), 0.0);
}

TEST(Reacquisition, TheMassCentreIsTheCornersMeanAndOnTheLeftTurnsLeft) {
  // (3.28): m10 / m00, the ordinates play no part
  EXPECT_NEAR(massCentreX({{-0.5, 0.0}, {0.1, 1.0}, {0.3, -2.0}, {-0.3, 0.4}}), -0.1, 1e-12);
  // a poster left of the axis (x_mc < 0): a left turn (w > 0), proportional to λ_h (3.27)
  const std::vector<Vec2> left{{-0.4, 0.1}, {-0.2, 0.1}, {-0.2, 0.3}, {-0.4, 0.3}};
  EXPECT_NEAR(reacquisitionOmega(left, 0.5), 0.5 * std::atan(0.3), 1e-12);
  EXPECT_NEAR(reacquisitionOmega(left, 1.0), 2 * reacquisitionOmega(left, 0.5), 1e-12);
  // no corners: no mass centre, no turn
  EXPECT_EQ(massCentreX({}), 0.0);
  EXPECT_EQ(targetBearing({}), 0.0);
  EXPECT_EQ(reacquisitionOmega({}, 0.8), 0.0);
}
