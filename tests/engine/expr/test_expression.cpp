#include <gtest/gtest.h>

#include <cmath>

#include "acausim/engine/expr/Expression.h"
#include "acausim/engine/expr/Transform.h"
#include "tests/engine/expr/SameGraph.h"

using namespace acausim;

namespace {
Expression var(int i) { return makeLeaf(Operation::Variable, i); }
double at(const Expression& e, double x0, double x1 = 0) {
  return evaluate(e, [&](const ExpressionNode& n) { return n.index == 0 ? x0 : x1; });
}
std::string text(const Expression& e) {
  return toString(e, [](const ExpressionNode& n) { return n.index == 0 ? std::string("x") : std::string("y"); });
}
}  // namespace

TEST(Expression, ConstantsFoldAtConstruction) {
  const Expression e = constant(2.0) * 3.0 + sin(constant(0.0));
  ASSERT_TRUE(e.isConstant());
  EXPECT_DOUBLE_EQ(e.constantValue(), 6.0);
  EXPECT_DOUBLE_EQ(pow(constant(2.0), 10.0).constantValue(), 1024.0);
  EXPECT_DOUBLE_EQ(ifThenElse(constant(1.0) < 2.0, 5.0, 7.0).constantValue(), 5.0);
}

TEST(Expression, IdentitiesKeepGraphsSmall) {
  const Expression x = var(0);
  EXPECT_TRUE((x + 0.0).sameNodeAs(x));
  EXPECT_TRUE((0.0 + x).sameNodeAs(x));
  EXPECT_TRUE((x * 1.0).sameNodeAs(x));
  EXPECT_TRUE((x * 0.0).isConstant(0.0));
  EXPECT_TRUE((x - x).isConstant(0.0));
  EXPECT_TRUE((-(-x)).sameNodeAs(x));
  EXPECT_TRUE(pow(x, 1.0).sameNodeAs(x));
  EXPECT_TRUE((x / 1.0).sameNodeAs(x));
}

TEST(Expression, EvaluatesEveryOperation) {
  const Expression x = var(0), y = var(1);
  EXPECT_DOUBLE_EQ(at(x * x - 3.0 * y, 2.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(at(atan2(y, x), 1.0, 1.0), M_PI / 4);
  EXPECT_DOUBLE_EQ(at(sqrt(x) + exp(y) + log(x), 4.0, 0.0), 2.0 + 1.0 + std::log(4.0));
  EXPECT_DOUBLE_EQ(at(abs(x) * sign(x), -3.0), -3.0);
  EXPECT_DOUBLE_EQ(at(min(x, y) + max(x, y), 2.0, 5.0), 7.0);
  EXPECT_DOUBLE_EQ(at(ifThenElse(x > y, x, y), 2.0, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(at(ifThenElse(x >= 2.0 && y <= 5.0, 1.0, 0.0), 2.0, 5.0), 1.0);
  EXPECT_DOUBLE_EQ(at(ifThenElse(!(x < 1.0) || y < 0.0, 1.0, 0.0), 0.5, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(at(tan(x) - std::tan(0.3) + asin(y) + acos(y) + atan(x), 0.3, 0.2), M_PI / 2 + std::atan(0.3));
  EXPECT_DOUBLE_EQ(at(noEvent(x) / y, 3.0, 2.0), 1.5);
}

TEST(Expression, PrintsInfixWithNames) {
  const Expression x = var(0), y = var(1);
  EXPECT_EQ(text(x * (y + 2.0)), "x * (y + 2)");
  EXPECT_EQ(text(x - (y - x)), "x - (y - x)");
  EXPECT_EQ(text(sin(x) / y), "sin(x) / y");
  EXPECT_EQ(text(-x), "-x");
}

TEST(Expression, SharedNodesCountOnce) {
  const Expression x = var(0);
  Expression s = sin(x);
  Expression e = s * s + s;  // sin(x) shared three times
  EXPECT_EQ(countNodes(e), 4u);  // x, sin, *, + (the shared sin counted once)
}

TEST(Expression, SubstituteReplacesLeaves) {
  const Expression x = var(0), y = var(1);
  const Expression e = x * x + y;
  const Expression r = substitute(e, [&](const Expression& leaf) -> std::optional<Expression> {
    if (leaf.index() == 1) return x * 2.0;
    return std::nullopt;
  });
  EXPECT_DOUBLE_EQ(at(r, 3.0, 100.0), 15.0);
  EXPECT_EQ(collectLeaves(e, Operation::Variable), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(collectLeaves(r, Operation::Variable), (std::vector<std::int64_t>{0}));
}


// The compiler's walks keep their tables from one expression to the next (LeafCollector,
// Substitution::clear, FlatHashMap::clear): each result must be the one a fresh walk gives.
TEST(Expression, ReusedLeafCollectorGivesTheLeavesOfEachExpression) {
  const Expression x = var(0), y = var(1), z = var(2), p = makeLeaf(Operation::Parameter, 4);
  Expression big = 0.0;
  for (int k = 0; k < 300; ++k) big = big + var(k % 7) * sin(var(k));  // a large table first
  const std::vector<Expression> expressions = {big, x * y + p, sin(z) * sin(z), p * 2.0, constant(1.5), y, big + z};
  LeafCollector collector;
  std::vector<std::int64_t> leaves;
  for (const Expression& e : expressions) {
    collector.collect(e, Operation::Variable, leaves);
    EXPECT_EQ(leaves, collectLeaves(e, Operation::Variable));
    collector.collect(e, Operation::Parameter, leaves);
    EXPECT_EQ(leaves, collectLeaves(e, Operation::Parameter));
  }
  collector.collect(x * y + p, Operation::Variable, leaves);
  EXPECT_EQ(leaves, (std::vector<std::int64_t>{0, 1}));
}

TEST(Expression, ClearedSubstitutionRewritesAsANewOne) {
  const Expression x = var(0), y = var(1);
  int calls = 0;
  const LeafRewriter doubleY = [&](const Expression& leaf) -> std::optional<Expression> {
    ++calls;
    if (leaf.operation() == Operation::Variable && leaf.index() == 1) return y * 2.0;
    return std::nullopt;
  };
  Substitution reused(doubleY);
  const std::vector<Expression> expressions = {x * y + y, sin(y) - x, x * y + y, y};
  for (const Expression& e : expressions) {
    reused.clear();
    const int before = calls;
    const Expression mine = reused(e);
    const int mineCalls = calls - before;
    const Expression fresh = substitute(e, doubleY);
    EXPECT_TRUE(test::sameGraph(mine, fresh)) << text(mine) << " vs " << text(fresh);
    EXPECT_EQ(mineCalls, calls - before - mineCalls);  // every leaf asked again after clear()
  }
  EXPECT_DOUBLE_EQ(at(reused(x * y + y), 3.0, 5.0), 3.0 * 10.0 + 10.0);
}

TEST(Expression, FlatHashMapClearKeepsNothing) {
  FlatHashMap<int, int> map;
  for (int k = 0; k < 5000; ++k) map.insert(k, 2 * k);
  map.clear();  // a large table for few entries afterwards: dropped
  EXPECT_TRUE(map.empty());
  for (int k = 0; k < 5000; ++k) ASSERT_EQ(map.find(k), nullptr);
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 40; ++k) EXPECT_TRUE(map.insert(k + round, k).second);
    EXPECT_EQ(map.size(), 40u);
    for (int k = 0; k < 40; ++k) ASSERT_NE(map.find(k + round), nullptr);
    EXPECT_EQ(*map.find(round + 39), 39);
    EXPECT_EQ(map.find(round + 40), nullptr);
    map.clear();  // a table in proportion: zeroed and kept
    EXPECT_EQ(map.find(round), nullptr);
  }
}
