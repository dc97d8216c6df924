#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "acausim/engine/expr/Differentiation.h"
#include "acausim/engine/expr/Gradient.h"
#include "acausim/engine/expr/Transform.h"
#include "tests/engine/expr/SameGraph.h"

using namespace acausim;

namespace {
Expression var(int i) { return makeLeaf(Operation::Variable, i); }
double at(const Expression& e, const std::vector<double>& x) {
  return evaluate(e, [&](const ExpressionNode& n) {
    if (n.operation == Operation::Time) return 0.7;
    if (n.operation == Operation::Parameter) return 1.3;
    return x[n.index];
  });
}
}  // namespace

// Every differentiable operation: the reverse sweep's partials against the forward mode's
// (an independent implementation, engine/expr/Differentiation.h) and against a central
// difference, at random points; the same variables must come out in the same order.
TEST(Gradient, MatchesForwardModeAndFiniteDifferences) {
  const Expression x = var(0), y = var(1), z = var(2), p = makeLeaf(Operation::Parameter, 0);
  const Expression shared = sin(x * y);  // one node read twice: its adjoint is summed
  const std::vector<Expression> functions = {
      x * y + x / y, pow(x, 3.0), pow(x, 2.0) * p, pow(x, y), shared * shared + shared * z, cos(x) * tan(y), asin(x / 3.0),
      acos(y / 3.0), atan(x * y), atan2(y, x), atan2(z, x * y), exp(x - y), log(x * x + 1.0), sqrt(x * x + y * y + z),
      abs(x - 0.1), min(x, y) * max(x, z), -x / (y + 3.0), (x + p) / (z * p), ifThenElse(x > y, x * x, y * y * y),
      noEvent(ifThenElse(x > 0.5, z, x * y)), x * time() + sign(y) * z, x - x * 1.0 + y};
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> uniform(0.2, 1.4);
  for (std::size_t f = 0; f < functions.size(); ++f) {
    const auto partials = gradient(functions[f], Operation::Variable);
    std::vector<std::int64_t> expectedVariables;
    for (auto v : collectLeaves(functions[f], Operation::Variable))
      if (!partialDerivative(functions[f], Operation::Variable, v).isConstant(0.0)) expectedVariables.push_back(v);
    ASSERT_EQ(partials.size(), expectedVariables.size()) << "function " << f;
    for (std::size_t k = 0; k < partials.size(); ++k) EXPECT_EQ(partials[k].first, expectedVariables[k]) << "function " << f;
    for (int trial = 0; trial < 10; ++trial) {
      const std::vector<double> point{uniform(generator), uniform(generator), uniform(generator)};
      for (const auto& [v, d] : partials) {
        const double forward = at(partialDerivative(functions[f], Operation::Variable, v), point);
        EXPECT_NEAR(at(d, point), forward, 1e-12 * (1 + std::fabs(forward))) << "function " << f << " variable " << v;
        const double h = 1e-6;
        std::vector<double> plus = point, minus = point;
        plus[v] += h;
        minus[v] -= h;
        const double fd = (at(functions[f], plus) - at(functions[f], minus)) / (2 * h);
        EXPECT_NEAR(at(d, point), fd, 1e-6 * (1 + std::fabs(fd))) << "function " << f << " variable " << v;
      }
    }
  }
}

TEST(Gradient, DropsPartialsThatCancelAndLeavesOtherKinds) {
  const Expression x = var(0), y = var(1), p = makeLeaf(Operation::Parameter, 0);
  // (x + p) - (x + 2): x cancels (1 - 1 folds to 0); y and p remain
  const auto partials = gradient((x + p) - (x + 2.0) + 3.0 * y * p, Operation::Variable);
  ASSERT_EQ(partials.size(), 1u);
  EXPECT_EQ(partials[0].first, 1);
  EXPECT_DOUBLE_EQ(at(partials[0].second, {0, 0}), 3.0 * 1.3);
  const auto byParameter = gradient(3.0 * y * p + p * p, Operation::Parameter);
  ASSERT_EQ(byParameter.size(), 1u);
  EXPECT_DOUBLE_EQ(at(byParameter[0].second, {0, 2.0}), 3.0 * 2.0 + 2 * 1.3);
}

// Distinct leaf nodes of one variable (makeLeaf makes a new node each time) add up.
TEST(Gradient, SumsDistinctNodesOfOneVariable) {
  const auto partials = gradient(var(4) * var(4) + 2.0 * var(4), Operation::Variable);
  ASSERT_EQ(partials.size(), 1u);
  EXPECT_EQ(partials[0].first, 4);
  std::vector<double> x(5, 0.0);
  x[4] = 3.0;
  EXPECT_DOUBLE_EQ(at(partials[0].second, x), 2 * 3.0 + 2.0);
}

// The point of the stage: a residual that reads n variables, such as a total energy, costs
// a sweep over its nodes, and the partials share the adjoints of the sum.
TEST(Gradient, WideSumIsDifferentiatedInOneSweep) {
  const int n = 2000;
  Expression energy = 0.0;
  for (int i = 0; i < n; ++i) energy += 0.5 * var(i) * var(i) + sin(var(i));
  const auto partials = gradient(energy, Operation::Variable);
  ASSERT_EQ(static_cast<int>(partials.size()), n);
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = 0.001 * i;
  for (int i = 0; i < n; i += 397) EXPECT_NEAR(at(partials[i].second, x), x[i] + std::cos(x[i]), 1e-14) << i;
}

TEST(Gradient, RejectsUnflattenedDerivatives) {
  EXPECT_THROW(gradient(der(makeLeaf(Operation::Symbol, 1)) * var(0), Operation::Variable), std::logic_error);
}

// The untaken branch of a conditional may overflow where it is not taken (the logistic's
// e^z / (1 + e^z) for large z, whose own partials are then inf/inf): its partials are
// selected away, as in forward mode, and never multiplied by a zero adjoint (0 * inf = NaN).
TEST(Gradient, UntakenBranchThatOverflowsDoesNotPoisonThePartial) {
  const Expression x = var(0), y = var(1);
  const Expression f = logistic(x, 0.0, 1000.0) * y + max(sqrt(x), y);
  const auto partials = gradient(f, Operation::Variable);
  ASSERT_EQ(partials.size(), 2u);
  for (const double point : {1.0, -1.0, 1e-3}) {
    const std::vector<double> p{point, 0.5};
    const double dx = at(partials[0].second, p), dy = at(partials[1].second, p);
    EXPECT_TRUE(std::isfinite(dx)) << point;
    EXPECT_NEAR(dx, at(partialDerivative(f, Operation::Variable, 0), p), 1e-12 * (1 + std::fabs(dx))) << point;
    EXPECT_NEAR(dy, at(partialDerivative(f, Operation::Variable, 1), p), 1e-12) << point;
  }
}

// GradientSweeper sweeps many residuals with the same buffers (conditionals' branches swept
// inside the sweep that reaches them, one set of buffers per depth): each expression's
// partials must be the graphs gradient() builds, for the same leaves in the same order.
TEST(Gradient, SweeperInARowMatchesTheOneShotFunction) {
  const Expression x = var(0), y = var(1), z = var(2);
  Expression many = 0.0;  // more leaves than the insertion sort handles, some leaf nodes repeated
  for (int k = 0; k < 60; ++k) many = many + var(k % 23) * var((7 * k) % 40) + sin(var(k % 5));
  const Expression shared = cos(x * y);
  const std::vector<Expression> expressions = {
      x * y + z, ifThenElse(noEvent(x > 0.0), min(y * y, z), max(x, shared * z)) * shared, many,
      logistic(x, 0.0, 50.0) * y + max(sqrt(x), y), many * ifThenElse(noEvent(y > z), x, many), constant(3.0), x};
  GradientSweeper sweeper(Operation::Variable);
  for (const Expression& e : expressions) {
    const auto mine = sweeper(e);
    const auto fresh = gradient(e, Operation::Variable);
    ASSERT_EQ(mine.size(), fresh.size());
    for (std::size_t k = 0; k < mine.size(); ++k) {
      EXPECT_EQ(mine[k].first, fresh[k].first);
      EXPECT_TRUE(test::sameGraph(mine[k].second, fresh[k].second)) << "partial " << k;
    }
  }
  const auto partials = sweeper(x * y + z);
  ASSERT_EQ(partials.size(), 3u);
  EXPECT_DOUBLE_EQ(at(partials[0].second, {2.0, 5.0, 1.0}), 5.0);
}
