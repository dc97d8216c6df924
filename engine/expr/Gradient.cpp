#include "acausim/engine/expr/Gradient.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>

#include "acausim/engine/expr/FlatHashMap.h"

namespace acausim {

namespace {

using Partials = std::vector<std::pair<std::int64_t, Expression>>;

// The partials of conditional nodes are selections of their branches' partials
// (d/dv if c then a else b = if c then da/dv else db/dv, and min/max alike), so a sweep does
// not descend into branches: each branch is a sweep of its own, whose partials the
// conditional selects between, as forward mode does. Handing adjoints down into both
// branches instead would multiply the untaken branch's zero adjoint by its local partials,
// which may be infinite there (the overflow-free logistic's other branch), and 0 * inf is NaN.
bool descends(Operation operation) {
  switch (operation) {
    case Operation::IfThenElse:
    case Operation::Min:
    case Operation::Max:
    // zero derivative: nothing below them matters
    case Operation::Pre:
    case Operation::Sample:
    case Operation::Sign:
    case Operation::Less:
    case Operation::LessEqual:
    case Operation::Greater:
    case Operation::GreaterEqual:
    case Operation::And:
    case Operation::Or:
    case Operation::Not: return false;
    default: return true;
  }
}

// The distinct nodes of the graph that a sweep visits, every node after its arguments
// (iterative post-order: derivative graphs are deep), and each node's position in it.
// Refilled for every sweep; its buffers are kept (see ReverseSweep::Scratch).
struct TopologicalOrder {
  std::vector<const Expression*> nodes;
  // per node, the positions of the arguments a sweep descends into (so that handing an
  // adjoint down needs no lookup)
  std::vector<std::array<int, 3>> argumentPositions;
  FlatHashMap<const ExpressionNode*, int, AddressHash> position;
  struct Frame {  // the walk: a node, its next argument, how many it descends into
    const Expression* e;
    int next, count;
    std::array<int, 3> positions;
  };
  std::vector<Frame> frames;

  static Frame frameOf(const Expression* e) {
    const int count = e->argumentCount() > 0 && descends(e->operation()) ? static_cast<int>(e->argumentCount()) : 0;
    return {e, 0, count, {-1, -1, -1}};
  }

  void fill(const Expression& root) {
    nodes.clear();
    argumentPositions.clear();
    position.clear();
    frames.clear();
    frames.push_back(frameOf(&root));
    while (!frames.empty()) {
      Frame& frame = frames.back();
      if (frame.next < frame.count) {
        const Expression* argument = &frame.e->node().arguments[static_cast<std::size_t>(frame.next)];
        if (const int* known = position.find(argument->get())) frame.positions[frame.next++] = *known;
        else frames.push_back(frameOf(argument));
        continue;
      }
      const int at = static_cast<int>(nodes.size());
      position.insert(frame.e->get(), at);
      nodes.push_back(frame.e);
      argumentPositions.push_back(frame.positions);
      frames.pop_back();
      if (!frames.empty()) {
        Frame& parent = frames.back();
        parent.positions[parent.next++] = at;
      }
    }
  }
};

// Sorts contributions by leaf index and sums those of one index (distinct leaf nodes may
// stand for the same variable); drops sums that are the constant 0.
Partials collect(Partials contributions) {
  // A residual has few leaves: a stable insertion sort, in place, for those (stable_sort
  // allocates a buffer at each call); the same order as stable_sort either way.
  auto byIndex = [](const auto& l, const auto& r) { return l.first < r.first; };
  if (contributions.size() <= 32) {
    for (std::size_t k = 1; k < contributions.size(); ++k) {
      if (!byIndex(contributions[k], contributions[k - 1])) continue;
      auto moving = std::move(contributions[k]);
      std::size_t at = k;
      for (; at > 0 && byIndex(moving, contributions[at - 1]); --at) contributions[at] = std::move(contributions[at - 1]);
      contributions[at] = std::move(moving);
    }
  } else {
    std::stable_sort(contributions.begin(), contributions.end(), byIndex);
  }
  // Sums of one index, in the order sorted, into the front of the same vector.
  std::size_t kept = 0;
  for (std::size_t k = 0; k < contributions.size(); ++k) {
    if (kept > 0 && contributions[kept - 1].first == contributions[k].first) {
      contributions[kept - 1].second = contributions[kept - 1].second + contributions[k].second;
    } else {
      if (kept != k) contributions[kept] = std::move(contributions[k]);
      ++kept;
    }
  }
  contributions.erase(contributions.begin() + static_cast<std::ptrdiff_t>(kept), contributions.end());
  contributions.erase(std::remove_if(contributions.begin(), contributions.end(), [](const auto& entry) { return entry.second.isConstant(0.0); }),
                      contributions.end());
  return contributions;
}

class ReverseSweep {
 public:
  explicit ReverseSweep(Operation kind) : kind_(kind) {}

  // The partials of a whole expression (the memo is for the branches of conditionals,
  // which belong to one expression: it is emptied first).
  Partials ofRoot(const Expression& root) {
    memo_.clear();
    return sweep(root);
  }

  // The partials of a sub-graph, memoized: a branch may be shared by several conditionals.
  std::shared_ptr<const Partials> of(const Expression& root) {
    if (const auto* found = memo_.find(root.get())) return found->second;
    auto partials = std::make_shared<const Partials>(sweep(root));
    memo_.insert(root.get(), std::make_pair(root, partials));
    return partials;
  }

 private:
  // if `condition` then (partials of a) else (partials of b), times w, per leaf.
  void select(const Expression& condition, const Expression& a, const Expression& b, const Expression& w, Partials& out) {
    const std::shared_ptr<const Partials> first = of(a), second = of(b);
    std::size_t i = 0, j = 0;
    while (i < first->size() || j < second->size()) {
      const std::int64_t u = i < first->size() ? (*first)[i].first : INT64_MAX, v = j < second->size() ? (*second)[j].first : INT64_MAX;
      const std::int64_t index = std::min(u, v);
      const Expression taken = u == index ? (*first)[i++].second : constant(0.0);
      const Expression other = v == index ? (*second)[j++].second : constant(0.0);
      const Expression partial = w * ifThenElse(condition, taken, other);
      if (!partial.isConstant(0.0)) out.emplace_back(index, partial);
    }
  }

  // The buffers of one sweep. A sweep of a conditional's branch runs inside the sweep that
  // reached the conditional, so there is one set per nesting depth.
  struct Scratch {
    TopologicalOrder order;
    std::vector<std::optional<Expression>> adjoint;  // empty: nothing arrived (zero)
  };
  struct Depth {  // takes the next set for the duration of one sweep
    explicit Depth(ReverseSweep& s) : sweep(s) {
      if (s.scratch_.size() == s.depth_) s.scratch_.push_back(std::make_unique<Scratch>());
      scratch = s.scratch_[s.depth_++].get();
    }
    ~Depth() { --sweep.depth_; }
    ReverseSweep& sweep;
    Scratch* scratch;
  };

  Partials sweep(const Expression& root) {
    const Depth depth(*this);
    TopologicalOrder& order = depth.scratch->order;
    order.fill(root);
    const int count = static_cast<int>(order.nodes.size());
    std::vector<std::optional<Expression>>& adjoint = depth.scratch->adjoint;
    adjoint.assign(static_cast<std::size_t>(count), std::nullopt);
    const std::array<int, 3>* argumentAt = nullptr;  // the positions of the current node's arguments
    auto hand = [&](int argument, const Expression& contribution) {
      if (contribution.isConstant(0.0)) return;
      std::optional<Expression>& sum = adjoint[static_cast<std::size_t>((*argumentAt)[static_cast<std::size_t>(argument)])];
      sum = sum ? *sum + contribution : contribution;
    };
    adjoint[count - 1] = constant(1.0);  // the root comes last in post-order

    Partials leaves;
    for (int k = count - 1; k >= 0; --k) {
      if (!adjoint[k]) continue;
      const Expression& e = *order.nodes[k];
      const Expression w = std::move(*adjoint[k]);
      adjoint[k].reset();
      argumentAt = &order.argumentPositions[static_cast<std::size_t>(k)];
      const ExpressionNode& n = e.node();
      const auto& a = n.arguments;
      switch (n.operation) {
        case Operation::Symbol:
        case Operation::Variable:
        case Operation::Parameter:
          if (n.operation == kind_) leaves.emplace_back(n.index, w);
          break;
        case Operation::Derivative: throw std::logic_error("gradient: der() must be flattened into a derivative variable first");
        case Operation::MultiplyAdd:
        case Operation::MultiplySubtract:
        case Operation::NegatedMultiplyAdd:
          throw std::logic_error("gradient: a fused tape operation in an expression (only tapes hold them)");
        case Operation::Add:
          hand(0, w);
          hand(1, w);
          break;
        case Operation::Subtract:
          hand(0, w);
          hand(1, -w);
          break;
        case Operation::Multiply:
          hand(0, w * a[1]);
          hand(1, a[0] * w);
          break;
        case Operation::Divide: {
          // d(a/b) = da/b - (a/b) db/b: the quotient e itself is reused, as in forward mode
          const Expression quotient = w / a[1];
          hand(0, quotient);
          if (!a[1].isConstant()) hand(1, -(quotient * e));
          break;
        }
        case Operation::Negate: hand(0, -w); break;
        case Operation::Power:
          if (a[1].isConstant()) {
            const double p = a[1].constantValue();
            hand(0, w * (p == 2.0 ? 2.0 * a[0] : p * pow(a[0], p - 1.0)));
          } else {
            const Expression we = w * e;
            hand(0, we * a[1] / a[0]);
            hand(1, we * log(a[0]));
          }
          break;
        case Operation::Sin: hand(0, w * cos(a[0])); break;
        case Operation::Cos: hand(0, -(w * sin(a[0]))); break;
        case Operation::Tan: hand(0, w * (1.0 + e * e)); break;
        case Operation::Asin: hand(0, w / sqrt(1.0 - a[0] * a[0])); break;
        case Operation::Acos: hand(0, -(w / sqrt(1.0 - a[0] * a[0]))); break;
        case Operation::Atan: hand(0, w / (1.0 + a[0] * a[0])); break;
        case Operation::Atan2: {
          // atan2(y, x): d = (x dy - y dx) / (x^2 + y^2)
          const Expression scaled = w / (a[0] * a[0] + a[1] * a[1]);
          hand(0, scaled * a[1]);
          hand(1, -(scaled * a[0]));
          break;
        }
        case Operation::Exp: hand(0, w * e); break;
        case Operation::Log: hand(0, w / a[0]); break;
        case Operation::Sqrt: hand(0, w / (2.0 * e)); break;
        case Operation::Abs: hand(0, w * sign(a[0])); break;
        case Operation::Min: select(noEvent(a[0] < a[1]), a[0], a[1], w, leaves); break;
        case Operation::Max: select(noEvent(a[0] > a[1]), a[0], a[1], w, leaves); break;
        case Operation::IfThenElse: select(a[0], a[1], a[2], w, leaves); break;
        case Operation::NoEvent: hand(0, w); break;
        // constants, time, event inputs, and the operations of zero derivative
        default: break;
      }
    }
    return collect(std::move(leaves));
  }

  Operation kind_;
  std::vector<std::unique_ptr<Scratch>> scratch_;
  std::size_t depth_ = 0;
  // node -> (node kept alive, its partials)
  FlatHashMap<const ExpressionNode*, std::pair<Expression, std::shared_ptr<const Partials>>, AddressHash> memo_;
};

}  // namespace

std::vector<std::pair<std::int64_t, Expression>> gradient(const Expression& root, Operation kind) {
  ReverseSweep sweep(kind);
  return sweep.ofRoot(root);
}

struct GradientSweeper::Sweep : ReverseSweep {
  using ReverseSweep::ReverseSweep;
};

GradientSweeper::GradientSweeper(Operation kind) : sweep_(std::make_unique<Sweep>(kind)) {}
GradientSweeper::~GradientSweeper() = default;

std::vector<std::pair<std::int64_t, Expression>> GradientSweeper::operator()(const Expression& e) { return sweep_->ofRoot(e); }

}  // namespace acausim
