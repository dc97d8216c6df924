#include "acausim/engine/compile/Tape.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "acausim/engine/expr/ScalarOperation.h"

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
  const TapeInstruction* ip = instructions_.data();
  const TapeInstruction* const end = ip + instructions_.size();
#if defined(__GNUC__)
  // Direct threading (GCC's labels as values): each handler jumps straight to the next
  // instruction's handler, so there is no bounds check, and one indirect jump per handler
  // for the branch predictor instead of a shared one. The table lists every Operation in
  // its declaration order (checked below); the cases not written out share `generic`.
  static_assert(static_cast<int>(Operation::Add) == 6 && static_cast<int>(Operation::Subtract) == 7 &&
                    static_cast<int>(Operation::Multiply) == 8 && static_cast<int>(Operation::Divide) == 9 &&
                    static_cast<int>(Operation::Negate) == 10 && static_cast<int>(Operation::Sin) == 12 &&
                    static_cast<int>(Operation::Cos) == 13 && static_cast<int>(Operation::MultiplyAdd) == 43 &&
                    static_cast<int>(Operation::MultiplySubtract) == 44 && static_cast<int>(Operation::NegatedMultiplyAdd) == 45 &&
                    static_cast<int>(Operation::Tan) == 14 && static_cast<int>(Operation::Min) == 24 &&
                    static_cast<int>(Operation::NoEvent) == 34 && static_cast<int>(Operation::SampleFlag) == 42,
                "Tape::evaluate's dispatch table follows the order of enum Operation");
  static const void* const dispatch[46] = {
      &&generic, &&generic, &&generic, &&generic, &&generic, &&generic,  // leaves, Derivative
      &&add, &&subtract, &&multiply, &&divide, &&negate, &&generic,     // Add .. Power
      &&sine, &&cosine,                                                 // Sin, Cos
      &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic,  // Tan .. Sign
      &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic,  // Min .. Not
      &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic, &&generic,  // NoEvent .. SampleFlag
      &&multiplyAdd, &&multiplySubtract, &&negatedMultiplyAdd};
#define ACAUSIM_NEXT                                        \
  do {                                                      \
    ++out;                                                  \
    if (++ip == end) goto done;                             \
    goto* dispatch[static_cast<std::uint8_t>(ip->operation)]; \
  } while (0)
  if (ip == end) goto done;
  goto* dispatch[static_cast<std::uint8_t>(ip->operation)];
add:
  *out = w[ip->a] + w[ip->b];
  ACAUSIM_NEXT;
subtract:
  *out = w[ip->a] - w[ip->b];
  ACAUSIM_NEXT;
multiply:
  *out = w[ip->a] * w[ip->b];
  ACAUSIM_NEXT;
divide:
  *out = w[ip->a] / w[ip->b];
  ACAUSIM_NEXT;
negate:
  *out = -w[ip->a];
  ACAUSIM_NEXT;
multiplyAdd:
  *out = w[ip->a] * w[ip->b] + w[ip->c];
  ACAUSIM_NEXT;
multiplySubtract:
  *out = w[ip->a] * w[ip->b] - w[ip->c];
  ACAUSIM_NEXT;
negatedMultiplyAdd:
  *out = w[ip->c] - w[ip->a] * w[ip->b];
  ACAUSIM_NEXT;
sine:
  *out = std::sin(w[ip->a]);
  ACAUSIM_NEXT;
cosine:
  *out = std::cos(w[ip->a]);
  ACAUSIM_NEXT;
generic:
  *out = applyOperation(ip->operation, w[ip->a], w[ip->b], w[ip->c]);
  ACAUSIM_NEXT;
#undef ACAUSIM_NEXT
done:
#else
  for (; ip != end; ++ip, ++out) {
    switch (ip->operation) {
      case Operation::Add: *out = w[ip->a] + w[ip->b]; break;
      case Operation::Subtract: *out = w[ip->a] - w[ip->b]; break;
      case Operation::Multiply: *out = w[ip->a] * w[ip->b]; break;
      case Operation::MultiplyAdd: *out = w[ip->a] * w[ip->b] + w[ip->c]; break;
      case Operation::MultiplySubtract: *out = w[ip->a] * w[ip->b] - w[ip->c]; break;
      case Operation::NegatedMultiplyAdd: *out = w[ip->c] - w[ip->a] * w[ip->b]; break;
      default: *out = applyOperation(ip->operation, w[ip->a], w[ip->b], w[ip->c]); break;
    }
  }
#endif
  for (const Store& s : stores_) w[s.target] = w[s.source];
}

int TapeBuilder::leafSlot(const ExpressionNode& leaf) {
  switch (leaf.operation) {
    case Operation::Constant: {
      std::uint64_t bits;
      std::memcpy(&bits, &leaf.value, sizeof bits);
      const auto [found, inserted] = constantSlot_.insert(bits, kConstantBase + static_cast<int>(constants_.size()));
      if (inserted) constants_.push_back(leaf.value);
      return *found;
    }
    case Operation::Symbol: throw std::logic_error("TapeBuilder: unflattened expression");
    default: {  // Variable, Parameter, Time, Discrete, Mode, ...: an input
      int slot = inputSlot_(leaf);
      if (slot < 0 || slot >= inputCount_) throw std::logic_error("TapeBuilder: leaf without an input slot");
      const auto stored = storedSlot_.empty() ? storedSlot_.end() : storedSlot_.find(slot);
      if (stored != storedSlot_.end()) slot = stored->second;  // a stored input: read the stored value
      else inputRead_[slot] = 1;
      return slot;
    }
  }
}

int TapeBuilder::instructionSlot(const ExpressionNode& node, const int* argumentSlots) {
  switch (node.operation) {
    case Operation::Derivative:
    case Operation::Pre:
    case Operation::Sample: throw std::logic_error("TapeBuilder: unflattened expression");
    case Operation::NoEvent: return argumentSlots[0];  // identity for evaluation
    default: break;
  }
  int s[3] = {argumentSlots[0], argumentSlots[1], argumentSlots[2]};
  // a + b and a * b are one value in either order (exact in IEEE arithmetic)
  if ((node.operation == Operation::Add || node.operation == Operation::Multiply) && s[1] < s[0]) std::swap(s[0], s[1]);
  const auto [found, inserted] =
      valueNumber_.insert(InstructionKey{node.operation, s[0], s[1], s[2]}, kInstructionBase + static_cast<int>(instructions_.size()));
  if (inserted) instructions_.push_back({node.operation, s[0], s[1], s[2]});
  return *found;
}

int TapeBuilder::slotOf(const Expression& root) {
  if (const int* known = memo_.find(root.get())) return *known;
  const ExpressionNode* top = root.get();
  if (top->arguments.empty()) {
    const int slot = leafSlot(*top);
    memo_.insert(top, slot);
    return slot;
  }
  // Iterative post-order walk (graphs from symbolic differentiation can be deep), arguments
  // from the last to the first: the order in which constants and instructions are numbered.
  // A frame collects its node's argument slots as they become known, so each argument is
  // looked up once. The frames are the builder's, kept from one output to the next.
  std::vector<Frame>& frames = frames_;
  frames.clear();
  frames.push_back({top, static_cast<int>(top->arguments.size()) - 1, {0, 0, 0}});
  int result = -1;
  while (!frames.empty()) {
    Frame& frame = frames.back();
    if (frame.next >= 0) {
      const ExpressionNode* argument = frame.node->arguments[static_cast<std::size_t>(frame.next)].get();
      if (const int* known = memo_.find(argument)) {
        frame.slots[frame.next--] = *known;
      } else if (argument->arguments.empty()) {
        const int slot = leafSlot(*argument);
        memo_.insert(argument, slot);
        frame.slots[frame.next--] = slot;
      } else {
        frames.push_back({argument, static_cast<int>(argument->arguments.size()) - 1, {0, 0, 0}});
      }
      continue;
    }
    const ExpressionNode* node = frame.node;
    const int slot = instructionSlot(*node, frame.slots);
    memo_.insert(node, slot);
    frames.pop_back();
    if (frames.empty()) {
      result = slot;
    } else {
      Frame& parent = frames.back();
      parent.slots[parent.next--] = slot;
    }
  }
  return result;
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
