#pragma once
// Whether an expression graph holds a node of some kinds (a predicate on the node's
// operation). One searcher serves all the expressions of a system, whose stages ask it at
// every level of a descent (alias elimination's linear forms ask "any variable below?",
// event extraction's rewriting asks "any relation, sample() or noEvent() below?"): the
// answer is memoized by node address with a byte per node, and the graph is walked by
// explicit frames in post-order, each argument looked up once, stopping below a node at
// its first argument that holds one. Linear in the graph's nodes over all questions.

#include <vector>

#include "acausim/engine/expr/Expression.h"
#include "acausim/engine/expr/FlatHashMap.h"

namespace acausim {

class NodeSearch {
 public:
  using Predicate = bool (*)(Operation);
  /// Whether a root's nodes stay alive while the searcher lives, so that no address in its
  /// memo can be freed and reused by another node: held by the caller's expressions
  /// (CallerKeepsRoots), or by the searcher, which then keeps every root it was asked about.
  enum class Roots { CallerKeeps, SearchKeeps };

  NodeSearch(Predicate holds, Roots roots) : holds_(holds), keepRoots_(roots == Roots::SearchKeeps) {}

  /// True if `root` or a node below it satisfies the predicate.
  bool operator()(const Expression& root);

 private:
  struct Frame {
    const ExpressionNode* node;
    std::size_t next;  // the argument to look at next
    bool holds;        // one below holds
  };
  Predicate holds_;
  bool keepRoots_;
  FlatHashMap<const ExpressionNode*, char, AddressHash> memo_;
  std::vector<Frame> frames_;
  std::vector<Expression> roots_;
};

}  // namespace acausim
