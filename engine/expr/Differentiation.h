#pragma once
// Symbolic forward-mode differentiation of expression graphs.
//
// One routine serves both uses of the compiler:
//  * partial derivatives dF/dv for the Jacobian (seed: 1 on leaf v, 0 elsewhere);
//  * total time derivatives d/dt for index reduction (seed: der(v) on each variable,
//    1 on time, 0 on parameters), i.e. the chain rule dF/dt = sum dF/dv * der(v) + dF/dt.
// Shared nodes are differentiated once (memoised), so the result stays a DAG.

#include "acausim/engine/expr/Expression.h"
#include "acausim/engine/expr/FlatHashMap.h"

namespace acausim {

/// Derivative of a leaf in the chosen direction.
using LeafDerivative = std::function<Expression(const ExpressionNode& leaf)>;

class Differentiator {
 public:
  explicit Differentiator(LeafDerivative seed) : seed_(std::move(seed)) {}
  Expression operator()(const Expression& e);
  /// Forgets every differentiated node (as a new Differentiator with the same seed, keeping
  /// the memory): for differentiating many expressions each on its own.
  void clear() { memo_.clear(); }

 private:
  LeafDerivative seed_;
  // Memo by node address; the key expression is stored too, so that no address can be
  // freed and reused by another node while this object lives.
  FlatHashMap<const ExpressionNode*, std::pair<Expression, Expression>, AddressHash> memo_;
};

/// dE/d(leaf of kind `kind` with index `index`), other leaves held constant.
Expression partialDerivative(const Expression& e, Operation kind, std::int64_t index);

/// d/dt of a flat expression; `derivativeOfVariable(i)` returns the expression standing for
/// der(variable i) (the caller creates derivative variables on demand).
Expression timeDerivative(const Expression& e, const std::function<Expression(std::int64_t variable)>& derivativeOfVariable);

/// timeDerivative for many expressions in a row (the equations index reduction
/// differentiates), with the same results: each is differentiated on its own, by one
/// Differentiator whose memo's memory is kept from one expression to the next.
class TimeDerivative {
 public:
  explicit TimeDerivative(std::function<Expression(std::int64_t variable)> derivativeOfVariable);
  TimeDerivative(const TimeDerivative&) = delete;  // its differentiator refers to this object
  TimeDerivative& operator=(const TimeDerivative&) = delete;
  Expression operator()(const Expression& e);

 private:
  std::function<Expression(std::int64_t variable)> derivativeOfVariable_;
  Differentiator differentiator_;
};

}  // namespace acausim
