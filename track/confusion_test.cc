#include "track/confusion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

std::vector<uint8_t> Items(int n, int correct) {
  std::vector<uint8_t> items(size_t(n), 0);
  for (int i = 0; i < correct; ++i) items[size_t(i * 7919 % n)] = 1;  // spread out
  return items;
}

TEST(BootstrapAccuracy, IntervalMatchesTheBinomialWidth) {
  // 600 of 1000: the normal approximation's 95% interval is 0.6 +- 0.0304.
  const AccuracyInterval a = BootstrapAccuracy(Items(1000, 600));
  EXPECT_DOUBLE_EQ(a.accuracy, 0.6);
  EXPECT_NEAR(a.low, 0.6 - 0.0304, 0.006);
  EXPECT_NEAR(a.high, 0.6 + 0.0304, 0.006);
  EXPECT_EQ(a.resamples, 2000);
  EXPECT_DOUBLE_EQ(a.level, 0.95);
}

TEST(BootstrapAccuracy, AllRightOrAllWrongHasNoWidth) {
  const AccuracyInterval right = BootstrapAccuracy(Items(50, 50));
  EXPECT_EQ(right.low, 1.0);
  EXPECT_EQ(right.high, 1.0);
  const AccuracyInterval wrong = BootstrapAccuracy(Items(50, 0));
  EXPECT_EQ(wrong.low, 0.0);
  EXPECT_EQ(wrong.high, 0.0);
  const AccuracyInterval none = BootstrapAccuracy(std::vector<uint8_t>{});
  EXPECT_EQ(none.accuracy, 0.0);
  EXPECT_EQ(none.high, 0.0);
}

TEST(BootstrapAccuracy, SeededAndNarrowerWithMoreItems) {
  BootstrapOptions options;
  options.seed = testing::kTestSeed;
  const AccuracyInterval a = BootstrapAccuracy(Items(200, 150), options);
  const AccuracyInterval b = BootstrapAccuracy(Items(200, 150), options);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const AccuracyInterval many = BootstrapAccuracy(Items(2000, 1500), options);
  EXPECT_LT(many.high - many.low, 0.5 * (a.high - a.low));
  options.level = 0.5;
  const AccuracyInterval half = BootstrapAccuracy(Items(200, 150), options);
  EXPECT_LT(half.high - half.low, a.high - a.low);
  EXPECT_LE(half.low, 0.75);
  EXPECT_GE(half.high, 0.75);
}

TEST(BootstrapAccuracy, RepeatedTrialsResampleTheItemsNotTheTrials) {
  // 1000 photos, each tested on three databases: agreeing trials are one
  // photo's outcome, so the interval is the 1000 photos' binomial one, not
  // that of 3000 independent trials.
  const std::vector<uint8_t> once = Items(1000, 600);
  const std::vector<double> thrice(once.begin(), once.end());
  const AccuracyInterval a = BootstrapAccuracy(once), b = BootstrapAccuracy(thrice);
  EXPECT_DOUBLE_EQ(a.low, b.low);
  EXPECT_DOUBLE_EQ(a.high, b.high);
  // Every photo right in two of its three trials: 2/3, and no width.
  const AccuracyInterval split = BootstrapAccuracy(std::vector<double>(300, 2.0 / 3));
  EXPECT_NEAR(split.accuracy, 2.0 / 3, 1e-12);
  EXPECT_NEAR(split.high - split.low, 0.0, 1e-12);
}

TEST(BootstrapAccuracy, BadOptionsNameTheField) {
  BootstrapOptions options;
  options.resamples = 10;
  EXPECT_NE(testing::ErrorOf([&] {
              BootstrapAccuracy(Items(10, 5), options);
            }).find("resamples"),
            std::string::npos);
  options = {};
  options.level = 1.0;
  EXPECT_NE(
      testing::ErrorOf([&] { BootstrapAccuracy(Items(10, 5), options); }).find("level"),
      std::string::npos);
  options.level = std::nan("");
  EXPECT_THROW(BootstrapAccuracy(Items(10, 5), options), OptionError);
}

}  // namespace
}  // namespace sleight
