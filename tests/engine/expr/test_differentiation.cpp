#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "acausim/engine/expr/Differentiation.h"
#include "acausim/engine/expr/Transform.h"
#include "tests/engine/expr/SameGraph.h"

using namespace acausim;

namespace {
Expression var(int i) { return makeLeaf(Operation::Variable, i); }
double at(const Expression& e, const std::vector<double>& x) {
  return evaluate(e, [&](const ExpressionNode& n) { return n.operation == Operation::Time ? 0.7 : x[n.index]; });
}
}  // namespace

// Every differentiable operation against a central difference at random points.
// Tolerance 1e-6 relative: central differences with h = 1e-6 have O(h^2) ~ 1e-12 truncation
// and ~1e-10 rounding error, so 1e-6 only fails on a wrong derivative.
TEST(Differentiation, PartialDerivativesMatchFiniteDifferences) {
  const Expression x = var(0), y = var(1);
  const std::vector<Expression> functions = {
      x * y + x / y, pow(x, 3.0), pow(x, y), sin(x * y), cos(x) * tan(y), asin(x / 3.0), acos(y / 3.0), atan(x * y),
      atan2(y, x), exp(x - y), log(x * x + 1.0), sqrt(x * x + y * y), abs(x - 0.1), min(x, y) * max(x, y), -x / (y + 3.0),
      ifThenElse(x > y, x * x, y * y * y)};
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(0.2, 1.4);
  for (std::size_t f = 0; f < functions.size(); ++f) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> point{uniform(generator), uniform(generator)};
      for (int v = 0; v < 2; ++v) {
        const Expression d = partialDerivative(functions[f], Operation::Variable, v);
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

TEST(Differentiation, TimeDerivativeAppliesTheChainRule) {
  // d/dt (x^2 + sin(t) y) = 2 x der(x) + cos(t) y + sin(t) der(y); der(x) = var 2, der(y) = var 3
  const Expression x = var(0), y = var(1);
  const Expression e = x * x + sin(time()) * y;
  const Expression d = timeDerivative(e, [](std::int64_t v) { return var(static_cast<int>(v) + 2); });
  const std::vector<double> p{1.5, -2.0, 0.3, 0.4};
  EXPECT_NEAR(at(d, p), 2 * 1.5 * 0.3 + std::cos(0.7) * -2.0 + std::sin(0.7) * 0.4, 1e-14);
}

TEST(Differentiation, ParametersAreConstantInTime) {
  const Expression p = makeLeaf(Operation::Parameter, 0);
  const Expression x = var(0);
  const Expression d = timeDerivative(p * x, [](std::int64_t) { return var(1); });
  EXPECT_DOUBLE_EQ(evaluate(d, [](const ExpressionNode& n) { return n.operation == Operation::Parameter ? 3.0 : (n.index == 1 ? 2.0 : 5.0); }), 6.0);
}

TEST(Differentiation, SharedSubgraphsStayShared) {
  // f = s^8 built by repeated squaring of s = sin(x): the derivative graph stays linear in size.
  const Expression x = var(0);
  Expression f = sin(x);
  for (int i = 0; i < 20; ++i) f = f * f;
  const Expression d = partialDerivative(f, Operation::Variable, 0);
  EXPECT_LT(countNodes(d), 200u);
}

// TimeDerivative differentiates many expressions with one memo's memory: each result must be
// the graph timeDerivative builds, with der() asked for in the same order.
TEST(Differentiation, TimeDerivativeInARowMatchesTheOneShotFunction) {
  const Expression x = var(0), y = var(1), t = time();
  const Expression s = sin(x * y);
  const std::vector<Expression> expressions = {x * x + sin(t) * y, s * s + s, y / x - ifThenElse(noEvent(x > y), x, y * y),
                                               s * s + s, sqrt(x) * exp(y), constant(2.0), y};
  std::vector<std::int64_t> asked, askedFresh;
  TimeDerivative reused([&](std::int64_t v) {
    asked.push_back(v);
    return var(static_cast<int>(v) + 2);
  });
  for (const Expression& e : expressions) {
    asked.clear();
    askedFresh.clear();
    const Expression mine = reused(e);
    const Expression fresh = timeDerivative(e, [&](std::int64_t v) {
      askedFresh.push_back(v);
      return var(static_cast<int>(v) + 2);
    });
    EXPECT_TRUE(test::sameGraph(mine, fresh));
    EXPECT_EQ(asked, askedFresh);
  }
  const std::vector<double> p{1.5, -2.0, 0.3, 0.4};
  EXPECT_NEAR(at(reused(x * x + sin(t) * y), p), 2 * 1.5 * 0.3 + std::cos(0.7) * -2.0 + std::sin(0.7) * 0.4, 1e-14);
}
