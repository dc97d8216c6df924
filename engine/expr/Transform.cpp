#include "acausim/engine/expr/Transform.h"

#include <algorithm>

#include "acausim/engine/expr/ScalarOperation.h"

namespace acausim {

Expression Substitution::operator()(const Expression& e) {
  if (const auto* found = memo_.find(e.get())) return found->second;
  const ExpressionNode& n = e.node();
  // Leaves, der() and pre() go to the callback (a node without arguments is a leaf).
  if (n.arguments.empty() || n.operation == Operation::Derivative || n.operation == Operation::Pre) {
    if (auto replacement = rewrite_(e)) {
      memo_.insert(e.get(), std::make_pair(e, *replacement));
      return std::move(*replacement);
    }
  }
  Expression result = e;
  if (!n.arguments.empty()) {
    ExpressionArguments arguments;
    bool changed = false;
    for (const Expression& a : n.arguments) {
      arguments.push((*this)(a));
      changed = changed || !arguments[arguments.size() - 1].sameNodeAs(a);
    }
    if (changed) result = makeNode(n.operation, std::move(arguments));
  }
  memo_.insert(e.get(), std::make_pair(e, result));
  return result;
}

Expression substitute(const Expression& e, const LeafRewriter& rewrite) {
  Substitution s(rewrite);
  return s(e);
}

namespace {
double evaluateMemo(const Expression& e, const LeafValue& leafValue, FlatHashMap<const ExpressionNode*, double, AddressHash>& memo) {
  if (const double* found = memo.find(e.get())) return *found;
  const ExpressionNode& n = e.node();
  double value;
  if (n.operation == Operation::Constant) {
    value = n.value;
  } else if (n.arguments.empty() || n.operation == Operation::Derivative || n.operation == Operation::Pre ||
             n.operation == Operation::Sample) {
    value = leafValue(n);
  } else {
    double x[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n.arguments.size(); ++i) x[i] = evaluateMemo(n.arguments[i], leafValue, memo);
    value = applyOperation(n.operation, x[0], x[1], x[2]);
  }
  memo.insert(e.get(), value);
  return value;
}
}  // namespace

double evaluate(const Expression& e, const LeafValue& leafValue) {
  if (e.isConstant()) return e.constantValue();  // as evaluateMemo gives it, without a memo
  FlatHashMap<const ExpressionNode*, double, AddressHash> memo;
  return evaluateMemo(e, leafValue, memo);
}

namespace {
// Visits every distinct node of the graph once (iteratively: derivative graphs are deep)
// until `visit` returns true; true if it did.
template <class Visit>
bool anyNode(const Expression& e, Visit visit) {
  if (e.node().arguments.empty()) return visit(e.node());  // a leaf (most start values): no walk
  FlatHashMap<const ExpressionNode*, char, AddressHash> seen;
  std::vector<const ExpressionNode*> stack{e.get()};
  while (!stack.empty()) {
    const ExpressionNode* n = stack.back();
    stack.pop_back();
    if (!seen.insert(n, 1).second) continue;
    if (visit(*n)) return true;
    for (const auto& a : n->arguments) stack.push_back(a.get());
  }
  return false;
}
}  // namespace

void LeafCollector::collect(const Expression& e, Operation kind, std::vector<std::int64_t>& leaves) {
  leaves.clear();
  seen_.clear();
  stack_.clear();
  // Only inner nodes go through the table: a leaf is recorded each time it is reached and
  // the duplicates are dropped by the sort, which is cheaper than a lookup per leaf.
  auto reach = [&](const ExpressionNode* n) {
    if (n->arguments.empty()) {
      if (n->operation == kind) leaves.push_back(n->index);
    } else if (seen_.insert(n, 1).second) {
      stack_.push_back(n);
    }
  };
  reach(e.get());
  while (!stack_.empty()) {
    const ExpressionNode* n = stack_.back();
    stack_.pop_back();
    for (const auto& a : n->arguments) reach(a.get());
  }
  std::sort(leaves.begin(), leaves.end());
  leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
}

std::vector<std::int64_t> collectLeaves(const Expression& e, Operation kind) {
  LeafCollector collector;
  std::vector<std::int64_t> result;
  collector.collect(e, kind, result);
  return result;
}

bool containsLeaf(const Expression& e, Operation kind) {
  return anyNode(e, [kind](const ExpressionNode& n) { return n.operation == kind; });
}

bool isRunConstant(const Expression& e) {
  return !anyNode(e, [](const ExpressionNode& n) {
    return n.arguments.empty() && n.operation != Operation::Constant && n.operation != Operation::Parameter;
  });
}

}  // namespace acausim
