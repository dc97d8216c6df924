#pragma once
// Graph-wide operations on expressions: substitution of leaves, tree evaluation, leaf
// collection. All of them visit each shared node once (memoised by node address), so a DAG
// produced by symbolic differentiation is never expanded into a tree.

#include <optional>
#include <unordered_map>
#include <vector>

#include "acausim/engine/expr/Expression.h"
#include "acausim/engine/expr/FlatHashMap.h"

namespace acausim {

/// Replaces leaves (and, if the callback wants, Derivative nodes): the callback sees each
/// leaf or Derivative node once and returns a replacement or nullopt to keep it.
using LeafRewriter = std::function<std::optional<Expression>(const Expression&)>;
Expression substitute(const Expression& e, const LeafRewriter& rewrite);

/// Memoised variant for rewriting many expressions that share nodes.
class Substitution {
 public:
  explicit Substitution(LeafRewriter rewrite) : rewrite_(std::move(rewrite)) {}
  Expression operator()(const Expression& e);
  /// Forgets every rewritten node (as a new Substitution with the same callback, keeping
  /// the memory): for rewriting many expressions each on its own, as substitute() does.
  void clear() { memo_.clear(); }

 private:
  LeafRewriter rewrite_;
  // Memo by node address; the key expression is stored too, so that no address can be
  // freed and reused by another node while this object lives.
  FlatHashMap<const ExpressionNode*, std::pair<Expression, Expression>, AddressHash> memo_;
};

/// Value of an expression, leaves valued by the callback (slow path: start values,
/// parameters, tests; hot loops use the compiled tape).
using LeafValue = std::function<double(const ExpressionNode&)>;
double evaluate(const Expression& e, const LeafValue& leafValue);

/// Distinct leaf indices of one kind (Variable, Parameter or Symbol), sorted.
std::vector<std::int64_t> collectLeaves(const Expression& e, Operation kind);

/// collectLeaves for many expressions in a row (the incidence of every equation of a
/// system): the walk's table and stack are kept from one expression to the next instead of
/// being allocated and grown again for each.
class LeafCollector {
 public:
  /// The distinct leaf indices of kind `kind` in `e`, sorted, into `leaves` (replaced).
  void collect(const Expression& e, Operation kind, std::vector<std::int64_t>& leaves);

 private:
  FlatHashMap<const ExpressionNode*, char, AddressHash> seen_;  // inner nodes visited
  std::vector<const ExpressionNode*> stack_;
};
/// True if the expression contains a leaf of that kind.
bool containsLeaf(const Expression& e, Operation kind);
/// True if no leaf of the expression can change during a simulation: constants and
/// parameters only (no variables, time, discrete or event inputs).
bool isRunConstant(const Expression& e);

}  // namespace acausim
