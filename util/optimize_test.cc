#include "util/optimize.h"

#include <gtest/gtest.h>

#include <cmath>

#include "util/error.h"

namespace sleight {
namespace {

double Rosenbrock(const std::vector<double>& x) {
  return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
}

TEST(Minimize, FindsTheRosenbrockMinimumWithBothAlgorithms) {
  for (Optimizer algorithm : {Optimizer::kNelderMead, Optimizer::kBobyqa}) {
    std::vector<double> x{-1.2, 1.0};
    MinimizeOptions options;
    options.algorithm = algorithm;
    options.relative_tolerance = 1e-10;
    options.cost_tolerance = 1e-14;
    const MinimizeSummary summary = Minimize(Rosenbrock, &x, options);
    EXPECT_NEAR(x[0], 1.0, 1e-4) << summary.OneLine();
    EXPECT_NEAR(x[1], 1.0, 1e-4);
    EXPECT_NEAR(summary.initial_cost, 24.2, 1e-9);
    EXPECT_LT(summary.final_cost, 1e-8);
    EXPECT_TRUE(summary.converged);
    EXPECT_GT(summary.evaluations, 10);
  }
}

TEST(Minimize, RespectsBounds) {
  // The unconstrained minimum (3, -2) lies outside the box.
  auto bowl = [](const std::vector<double>& x) {
    return std::pow(x[0] - 3, 2) + std::pow(x[1] + 2, 2);
  };
  std::vector<double> x{0, 0};
  MinimizeOptions options;
  options.lower = {-1, -1};
  options.upper = {1, 1};
  Minimize(bowl, &x, options);
  EXPECT_NEAR(x[0], 1, 1e-5);
  EXPECT_NEAR(x[1], -1, 1e-5);
}

TEST(Minimize, EvaluationLimitAndCallbackStop) {
  std::vector<double> x{-1.2, 1.0};
  MinimizeOptions options;
  options.max_evaluations = 20;
  MinimizeSummary summary = Minimize(Rosenbrock, &x, options);
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination, "evaluation limit reached");
  EXPECT_LE(summary.evaluations, 21);
  EXPECT_LE(summary.final_cost, summary.initial_cost);

  int calls = 0;
  x = {-1.2, 1.0};
  summary =
      Minimize(Rosenbrock, &x, MinimizeOptions{},
               [&](int, double, const std::vector<double>&) { return ++calls < 5; });
  EXPECT_EQ(summary.termination, "stopped by callback");
  EXPECT_EQ(calls, 5);
}

TEST(Minimize, BadOptions) {
  std::vector<double> x{0, 0};
  MinimizeOptions options;
  options.lower = {0};
  EXPECT_THROW(Minimize(Rosenbrock, &x, options), OptionError);
  options.lower = {1, 1};
  options.upper = {0, 0};
  EXPECT_THROW(Minimize(Rosenbrock, &x, options), OptionError);
}

}  // namespace
}  // namespace sleight
