#pragma once
// All partial derivatives of one expression in one sweep: symbolic reverse mode over the
// expression graph (adjoint propagation; Griewank & Walther, "Evaluating Derivatives", 2nd
// ed. 2008, section 3.2, here producing expressions instead of numbers, as CasADi's SX
// reverse mode does).
//
// The graph's distinct nodes are put in topological order once; the adjoint of the root is
// 1, and every node, parents before children, hands adjoint * (its partial with respect to
// an argument) to that argument; a node shared by several parents sums what they hand it.
// The adjoint of a leaf is then dE/d(leaf). The work is proportional to the number of
// distinct nodes of the graph, whatever the number of leaves: forward mode, one sweep per
// leaf (engine/expr/Differentiation.h), costs nodes x leaves, which is quadratic for a
// residual such as a total energy that reads every variable of the model.
//
// The partials are expressions built by the same factory (constant folding and identities),
// so a partial that cancels to zero is the constant 0 just as in forward mode, and adjoints
// of shared nodes are shared by the partials of every leaf below them.
// Conditionals (if-then-else, min, max) are where reverse mode differs: their partial is a
// selection between the partials of their branches, each branch swept on its own (shared
// branches once), so that the untaken branch's local partials, which may be infinite there,
// are never multiplied by its zero adjoint (see Gradient.cpp). Conditions are copied into
// the partials unchanged: the Jacobian is made after event extraction
// (engine/compile/EventExtraction.h), where every event-generating relation has become a
// Mode leaf, so the relations left are evaluated, never watched.

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "acausim/engine/expr/Expression.h"

namespace acausim {

/// dE/d(leaf) for every leaf of kind `kind` (Variable, Parameter, Symbol) in `e`, as
/// (leaf index, partial) sorted by index; partials that are the constant 0 are left out.
/// Other leaves (time, parameters when kind is Variable, event inputs) are held constant.
/// Throws std::logic_error on Derivative or fused tape operations, as the forward mode does.
std::vector<std::pair<std::int64_t, Expression>> gradient(const Expression& e, Operation kind);

/// gradient() for many expressions in a row (every residual of a system), with the same
/// results: the sweep's buffers are kept from one expression to the next instead of being
/// allocated and grown again for each.
class GradientSweeper {
 public:
  explicit GradientSweeper(Operation kind);
  ~GradientSweeper();
  std::vector<std::pair<std::int64_t, Expression>> operator()(const Expression& e);

 private:
  struct Sweep;
  std::unique_ptr<Sweep> sweep_;
};

}  // namespace acausim
