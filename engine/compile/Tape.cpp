#include "engine/compile/Tape.h"

#include "engine/expr/ScalarOperation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace acausim {

namespace {
// Provisional slot encoding during building.
constexpr int kConstantBase = 1 << 29;
constexpr int kInstructionBase = 1 << 30;
}  // namespace

void Tape::initializeWork(std::vector<double>& work) const {
  work.assign(static_cast<std::size_t>(std::max(workSize(), 1)), 0.0);
  for (std::size_t k = 0; k < constants_.size(); ++k) work[inputCount_ + k] = constants_[k];
}

TapeBuilder::TapeBuilder(int inputCount, InputSlot inputSlot)
    : inputCount_(inputCount), inputSlot_(std::move(inputSlot)), inputRead_(static_cast<std::size_t>(std::max(inputCount, 0)), 0) {}

void Tape::evaluate(double* w) const {
  double* out = w + firstInstructionSlot_;
  for (const TapeInstruction& i : instructions_) {
    double r;
    switch (i.operation) {
      case Operation::Add: r = w[i.a] + w[i.b]; break;
      case Operation::Subtract: r = w[i.a] - w[i.b]; break;
      case Operation::Multiply: r = w[i.a] * w[i.b]; break;
      case Operation::Divide: r = w[i.a] / w[i.b]; break;
      case Operation::Negate: r = -w[i.a]; break;
      case Operation::MultiplyAdd: r = w[i.a] * w[i.b] + w[i.c]; break;
      case Operation::MultiplySubtract: r = w[i.a] * w[i.b] - w[i.c]; break;
      case Operation::NegatedMultiplyAdd: r = w[i.c] - w[i.a] * w[i.b]; break;
      case Operation::Sin: r = std::sin(w[i.a]); break;
      case Operation::Cos: r = std::cos(w[i.a]); break;
      default: r = applyOperation(i.operation, w[i.a], w[i.b], w[i.c]); break;
    }
    *out++ = r;
  }
  for (const Store& s : stores_) w[s.target] = w[s.source];
}

int TapeBuilder::slotOf(const Expression& root) {
  // Iterative post-order walk: graphs from symbolic differentiation can be deep.
  std::vector<std::pair<const Expression*, bool>> stack{{&root, false}};
  while (!stack.empty()) {
    auto [e, expanded] = stack.back();
    const ExpressionNode* node = e->get();
    if (memo_.count(node)) {
      stack.pop_back();
      continue;
    }
    if (!expanded && !node->arguments.empty()) {
      stack.back().second = true;
      for (const auto& a : node->arguments)
        if (!memo_.count(a.get())) stack.push_back({&a, false});
      continue;
    }
    stack.pop_back();
    int slot;
    switch (node->operation) {
      case Operation::Constant: {
        std::uint64_t bits;
        std::memcpy(&bits, &node->value, sizeof bits);
        auto [it, inserted] = constantSlot_.emplace(bits, kConstantBase + static_cast<int>(constants_.size()));
        if (inserted) constants_.push_back(node->value);
        slot = it->second;
        break;
      }
      case Operation::Symbol:
      case Operation::Derivative:
      case Operation::Pre:
      case Operation::Sample: throw std::logic_error("TapeBuilder: unflattened expression");
      case Operation::NoEvent: slot = memo_.at(node->arguments[0].get()); break;  // identity for evaluation
      default: {
        if (node->arguments.empty()) {  // Variable, Parameter, Time, Discrete, Mode, ...: an input
          slot = inputSlot_(*node);
          if (slot < 0 || slot >= inputCount_) throw std::logic_error("TapeBuilder: leaf without an input slot");
          const auto stored = storedSlot_.find(slot);
          if (stored != storedSlot_.end()) slot = stored->second;  // a stored input: read the stored value
          else inputRead_[slot] = 1;
          break;
        }
        int s[3] = {0, 0, 0};
        for (std::size_t i = 0; i < node->arguments.size(); ++i) s[i] = memo_.at(node->arguments[i].get());
        // a + b and a * b are one value in either order (exact in IEEE arithmetic)
        if ((node->operation == Operation::Add || node->operation == Operation::Multiply) && s[1] < s[0]) std::swap(s[0], s[1]);
        auto key = std::make_tuple(static_cast<int>(node->operation), s[0], s[1], s[2]);
        auto found = valueNumber_.find(key);
        if (found != valueNumber_.end()) {
          slot = found->second;
        } else {
          slot = kInstructionBase + static_cast<int>(instructions_.size());
          instructions_.push_back({node->operation, s[0], s[1], s[2]});
          valueNumber_.emplace(key, slot);
        }
      }
    }
    memo_.emplace(node, slot);
  }
  return memo_.at(root.get());
}

int TapeBuilder::addOutput(const Expression& e) {
  keepAlive_.push_back(e);
  outputs_.push_back(slotOf(e));
  return static_cast<int>(outputs_.size()) - 1;
}

void TapeBuilder::addStore(int target, const Expression& e) {
  if (target < 0 || target >= inputCount_) throw std::logic_error("TapeBuilder: store into a slot that is not an input");
  if (inputRead_[target] || storedSlot_.count(target)) throw std::logic_error("TapeBuilder: store into an input already read or stored");
  keepAlive_.push_back(e);
  const int source = slotOf(e);
  stores_.push_back({source, target});
  storedSlot_.emplace(target, source);
}

Tape TapeBuilder::build() {
  Tape t;
  t.inputCount_ = inputCount_;
  t.constants_ = constants_;
  t.firstInstructionSlot_ = inputCount_ + static_cast<int>(constants_.size());
  auto fix = [&](int s) {
    if (s >= kInstructionBase) return t.firstInstructionSlot_ + (s - kInstructionBase);
    if (s >= kConstantBase) return inputCount_ + (s - kConstantBase);
    return s;
  };
  t.instructions_ = instructions_;
  for (auto& i : t.instructions_) {
    const int arity = operationArity(i.operation);
    i.a = arity > 0 ? fix(i.a) : 0;
    i.b = arity > 1 ? fix(i.b) : 0;
    i.c = arity > 2 ? fix(i.c) : 0;
  }
  for (int s : outputs_) t.outputs_.push_back(fix(s));
  for (Tape::Store s : stores_) {
    s.source = fix(s.source);
    t.stores_.push_back(s);
  }
  return t;
}

}  // namespace acausim
