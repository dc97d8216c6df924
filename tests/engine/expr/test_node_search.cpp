// NodeSearch (engine/expr/NodeSearch.h) against a plain recursive search written here, on
// graphs that share nodes, with one searcher asked many questions in a row (its memo kept).
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <vector>

#include "acausim/engine/expr/NodeSearch.h"

namespace acausim {
namespace {

bool isVariable(Operation op) { return op == Operation::Variable; }
bool isSine(Operation op) { return op == Operation::Sin; }

// The reference: a recursive walk over every path (the graphs here are small).
bool holdsByRecursion(const Expression& e, NodeSearch::Predicate holds) {
  if (holds(e.operation())) return true;
  for (std::size_t i = 0; i < e.argumentCount(); ++i)
    if (holdsByRecursion(e.argument(i), holds)) return true;
  return false;
}

TEST(NodeSearch, AnswersAsARecursiveSearchOnSharedGraphs) {
  // Random graphs over two variables, a parameter and constants, whose later nodes reuse
  // earlier ones (shared sub-graphs), asked about in an order that mixes roots and inner nodes.
  std::mt19937 random(3);
  std::vector<Expression> nodes = {makeLeaf(Operation::Parameter, 0), constant(2.0), constant(-0.5), time()};
  const std::size_t leaves = nodes.size();
  for (int k = 0; k < 400; ++k) {
    const Expression& a = nodes[random() % nodes.size()];
    const Expression& b = nodes[random() % nodes.size()];
    switch (random() % 6) {
      case 0: nodes.push_back(a + b); break;
      case 1: nodes.push_back(a * b); break;
      case 2: nodes.push_back(sin(a)); break;
      case 3: nodes.push_back(a - b); break;
      case 4: nodes.push_back(makeLeaf(Operation::Variable, static_cast<std::int64_t>(random() % 2)) * a); break;
      default: nodes.push_back(cos(b)); break;
    }
  }
  NodeSearch variables(isVariable, NodeSearch::Roots::CallerKeeps), sines(isSine, NodeSearch::Roots::SearchKeeps);
  int withVariable = 0, withSine = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Expression& e = nodes[(i * 7919) % nodes.size()];
    const bool v = holdsByRecursion(e, isVariable), s = holdsByRecursion(e, isSine);
    EXPECT_EQ(variables(e), v) << i;
    EXPECT_EQ(sines(e), s) << i;
    EXPECT_EQ(variables(e), v) << i << " (asked again: from the memo)";
    withVariable += v ? 1 : 0;
    withSine += s ? 1 : 0;
  }
  // Both answers occur (the test would not notice a searcher that always says one of them).
  EXPECT_GT(withVariable, 0);
  EXPECT_LT(withVariable, static_cast<int>(nodes.size()));
  EXPECT_GT(withSine, 0);
  EXPECT_LT(withSine, static_cast<int>(nodes.size()));
  for (std::size_t i = 0; i < leaves; ++i) EXPECT_FALSE(variables(nodes[i]));
}

TEST(NodeSearch, KeptRootsOutliveTheCaller) {
  // With Roots::SearchKeeps the searcher holds what it was asked about: a node freed by the
  // caller cannot be replaced at the same address by one with another answer.
  NodeSearch sines(isSine, NodeSearch::Roots::SearchKeeps);
  for (int k = 0; k < 200; ++k) {
    const Expression x = makeLeaf(Operation::Variable, k);
    EXPECT_EQ(sines(k % 2 == 0 ? sin(x) + x : cos(x) * x), k % 2 == 0) << k;
  }
}

}  // namespace
}  // namespace acausim
