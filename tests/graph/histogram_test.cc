// The report's percentiles come from this histogram: they must be within its resolution.
#include "graph/histogram.h"

#include <gtest/gtest.h>

#include <random>

namespace deixis::graph {
namespace {

TEST(Histogram, QuantilesAreWithinTwoPercentOfTheExactOnes) {
  Histogram h;
  std::vector<int64_t> values;
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> d(10.0, 1.5);
  for (int i = 0; i < 100000; ++i) {
    int64_t v = static_cast<int64_t>(d(rng));
    values.push_back(v);
    h.Add(v);
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const double exact = static_cast<double>(values[static_cast<size_t>(q * values.size()) - 1]);
    EXPECT_NEAR(static_cast<double>(h.Quantile(q)), exact, 0.02 * exact) << "q=" << q;
  }
  EXPECT_EQ(h.max(), values.back());
  EXPECT_EQ(h.min(), values.front());
  EXPECT_EQ(h.count(), 100000u);
}

TEST(Histogram, SmallValuesAreExact) {
  Histogram h;
  for (int v = 1; v <= 50; ++v) h.Add(v);
  EXPECT_EQ(h.Quantile(0.5), 25);
  EXPECT_EQ(h.Quantile(1.0), 50);
}

TEST(Histogram, EmptyReportsZero) {
  Histogram h;
  EXPECT_EQ(h.Quantile(0.5), 0);
  EXPECT_EQ(h.max(), 0);
}

}  // namespace
}  // namespace deixis::graph
