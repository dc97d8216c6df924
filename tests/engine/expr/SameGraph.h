#pragma once
// Structural equality of two expression graphs, sharing included, for the tests of walks that
// keep their memory from one expression to the next: each result must be the very graph a
// fresh walk builds (same operations, constants by their bits, indices, argument order, and
// one node exactly where the other has one node).

#include <cstring>
#include <map>

#include "acausim/engine/expr/Expression.h"

namespace acausim::test {

inline bool sameGraph(const Expression& a, const Expression& b, std::map<const ExpressionNode*, const ExpressionNode*>& pairs,
                      std::map<const ExpressionNode*, const ExpressionNode*>& reverse) {
  const auto [at, inserted] = pairs.emplace(a.get(), b.get());
  if (!inserted) return at->second == b.get();
  if (!reverse.emplace(b.get(), a.get()).second) return false;  // b's node already stands for another
  if (a.operation() != b.operation() || a.index() != b.index() || a.argumentCount() != b.argumentCount()) return false;
  if (std::memcmp(&a.node().value, &b.node().value, sizeof(double)) != 0) return false;
  for (std::size_t i = 0; i < a.argumentCount(); ++i)
    if (!sameGraph(a.argument(i), b.argument(i), pairs, reverse)) return false;
  return true;
}

inline bool sameGraph(const Expression& a, const Expression& b) {
  std::map<const ExpressionNode*, const ExpressionNode*> pairs, reverse;
  return sameGraph(a, b, pairs, reverse);
}

}  // namespace acausim::test
