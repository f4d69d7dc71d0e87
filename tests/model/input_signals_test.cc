// Pilot input signals have the shapes flight-test engineers fly.
#include "model/input_signals.h"

#include <cmath>

#include <gtest/gtest.h>

namespace aeroid {
namespace {

TEST(InputSignal, Multistep3211HasItsThreeTwoOneOnePattern) {
  InputSignal s = InputSignal::Multistep3211(1.0, 0.5, 0.1);
  EXPECT_EQ(s.Value(0.9), 0.0);
  EXPECT_EQ(s.Value(1.1), 0.1);  // 3 units up
  EXPECT_EQ(s.Value(2.4), 0.1);
  EXPECT_EQ(s.Value(2.6), -0.1);  // 2 down
  EXPECT_EQ(s.Value(3.4), -0.1);
  EXPECT_EQ(s.Value(3.6), 0.1);   // 1 up
  EXPECT_EQ(s.Value(4.1), -0.1);  // 1 down
  EXPECT_EQ(s.Value(4.6), 0.0);
}

TEST(InputSignal, DoubletIsAntisymmetricAndEndsAtZero) {
  InputSignal s = InputSignal::Doublet(2.0, 1.0, -0.05);
  EXPECT_EQ(s.Value(2.5), -0.05);
  EXPECT_EQ(s.Value(3.5), 0.05);
  EXPECT_EQ(s.Value(4.5), 0.0);
}

TEST(InputSignal, SweptSineStartsAndEndsAtRestWithTheRequestedPeak) {
  InputSignal s = InputSignal::SweptSine(0.0, 20.0, 0.1, 2.0, 0.08, 2.0);
  EXPECT_NEAR(s.Value(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.Value(20.0 - 1e-9), 0.0, 1e-6);
  EXPECT_EQ(s.Value(20.5), 0.0);
  EXPECT_NEAR(s.PeakAbs(20.0), 0.08, 1e-3);
  // Instantaneous frequency rises linearly: count zero crossings in the last
  // 5 s (f from 1.525 to 2.0 Hz, mean 1.76 Hz -> ~17.6 crossings).
  int crossings = 0;
  for (double t = 15.0; t < 20.0; t += 1e-3)
    if ((s.Value(t) > 0) != (s.Value(t + 1e-3) > 0)) ++crossings;
  EXPECT_NEAR(crossings, 17.6, 1.5);
}

TEST(InputSignal, RampHoldRampsHoldsAndReturns) {
  InputSignal s = InputSignal::RampHold(1.0, 2.0, 0.4, 10.0);
  EXPECT_NEAR(s.Value(2.0), 0.2, 1e-12);
  EXPECT_NEAR(s.Value(5.0), 0.4, 1e-12);
  EXPECT_NEAR(s.Value(11.0), 0.2, 1e-12);
  EXPECT_NEAR(s.Value(13.0), 0.0, 1e-12);
  InputSignal sum = s + InputSignal::Pulse(4.0, 1.0, 0.1);
  EXPECT_NEAR(sum.Value(4.5), 0.5, 1e-12);
}

}  // namespace
}  // namespace aeroid
