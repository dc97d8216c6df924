#include "acausim/engine/compile/EventExtraction.h"

#include <map>
#include <stdexcept>
#include <unordered_map>

#include "acausim/engine/expr/FlatHashMap.h"
#include "acausim/engine/expr/NodeSearch.h"

namespace acausim {

bool relationHolds(Operation operation, double g) {
  switch (operation) {
    case Operation::Less: return g < 0;
    case Operation::LessEqual: return g <= 0;
    case Operation::Greater: return g > 0;
    case Operation::GreaterEqual: return g >= 0;
    default: throw std::logic_error("relationHolds: not a relation");
  }
}

namespace {

class Extractor {
 public:
  explicit Extractor(FlatSystem& system) : system_(system) {
    // Leaf names unique per kind, so equal texts mean structurally equal relations.
    namer_ = [](const ExpressionNode& n) { return std::string(operationName(n.operation)) + "#" + std::to_string(n.index); };
  }

  Expression rewrite(const Expression& e, bool insideNoEvent) {
    // Most residuals hold nothing rewrite() changes (a relation, sample() or noEvent()); the
    // search, memoized over the whole system with a byte per node, is cheaper than the
    // rewriting walk, which would give such a graph back unchanged.
    if (!holdsEventOperation_(e)) return e;
    auto& memo = memo_[insideNoEvent ? 1 : 0];
    if (const auto* found = memo.find(e.get())) return found->second;
    Expression result = e;
    const Operation op = e.operation();
    if (op == Operation::NoEvent) {
      result = rewrite(e.argument(0), true);
    } else if (isRelation(op) && !insideNoEvent) {
      const Expression lhs = rewrite(e.argument(0), insideNoEvent), rhs = rewrite(e.argument(1), insideNoEvent);
      const std::string key = std::string(operationName(op)) + "|" + toString(lhs, namer_) + "|" + toString(rhs, namer_);
      auto [it, inserted] = relationIndex_.emplace(key, static_cast<int>(structure_.relations.size()));
      if (inserted)
        structure_.relations.push_back({op, lhs - rhs, system_.text(lhs) + " " + operationName(op) + " " + system_.text(rhs)});
      result = makeLeaf(Operation::Mode, it->second);
    } else if (op == Operation::Sample) {
      const std::string text = "sample(" + system_.text(e.argument(0)) + ", " + system_.text(e.argument(1)) + ")";
      auto [it, inserted] = sampleIndex_.emplace(text, static_cast<int>(structure_.samples.size()));
      if (inserted) structure_.samples.push_back({e.argument(0), e.argument(1), text});
      result = makeLeaf(Operation::SampleFlag, it->second);
    } else if (e.argumentCount() > 0) {
      ExpressionArguments arguments;
      bool changed = false;
      for (std::size_t i = 0; i < e.argumentCount(); ++i) {
        arguments.push(rewrite(e.argument(i), insideNoEvent));
        changed = changed || !arguments[i].sameNodeAs(e.argument(i));
      }
      if (changed) result = makeNode(op, std::move(arguments));
    }
    memo.insert(e.get(), std::make_pair(e, result));
    return result;
  }

  EventStructure run() {
    for (auto& e : system_.equations) e.residual = rewrite(e.residual, false);
    for (auto& w : system_.whens)
      for (auto& b : w.branches) b.condition = rewrite(b.condition, false);
    return std::move(structure_);
  }

 private:
  FlatSystem& system_;
  LeafNamer namer_;
  EventStructure structure_;
  std::map<std::string, int> relationIndex_, sampleIndex_;
  // per insideNoEvent (0, 1): node -> (node kept alive, rewritten node)
  FlatHashMap<const ExpressionNode*, std::pair<Expression, Expression>, AddressHash> memo_[2];
  NodeSearch holdsEventOperation_{[](Operation op) { return op == Operation::NoEvent || op == Operation::Sample || isRelation(op); },
                                  NodeSearch::Roots::SearchKeeps};
};

}  // namespace

EventStructure extractEvents(FlatSystem& system) { return Extractor(system).run(); }

}  // namespace acausim
