#pragma once
// The compiled form of an expression graph: a flat instruction list over one array of
// doubles ("work"), in the manner of CasADi's SXFunction. Layout of work:
//   [0, inputCount)                inputs the caller writes (variables, parameters, time)
//   [inputCount, +constants)       constants, written once by initializeWork()
//   [.., +instructions)            one slot per instruction, in order
// Building a tape numbers values (Cocke's value numbering): two nodes with the same
// operation on the same slots share one slot, so common subexpressions are computed once
// across all outputs, whether the graph shared them or not.
//
// A tape may also store values into input slots (TapeBuilder::addStore): the explicit
// elimination of the integrator (engine/selection/ExplicitElimination.h) computes eliminated
// variables this way, in order, before the residuals that read them. The builder rewires
// every later reader of a stored input to the stored value's own slot, so the instruction
// list is one straight run; the stores are copies made after it, for the callers that read
// the variables from the work array. A store must come before every instruction that reads
// its slot (the builder checks it).
//
// The interpreter is direct-threaded over 16-byte instructions (Tape.cpp), each handler
// loading only the operands it has; specialized tapes also hold fused multiply-adds
// (TapeSpecialization.h).

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "acausim/engine/expr/Expression.h"
#include "acausim/engine/expr/FlatHashMap.h"

namespace acausim {

struct TapeInstruction {
  Operation operation;
  std::int32_t a, b, c;  // argument slots (unused ones are 0)
};

/// An instruction as a value-numbering key (operation and argument slots).
struct InstructionKey {
  Operation operation = Operation::Constant;
  std::int32_t a = 0, b = 0, c = 0;
  bool operator==(const InstructionKey& o) const { return operation == o.operation && a == o.a && b == o.b && c == o.c; }
};
struct InstructionKeyHash {
  std::size_t operator()(const InstructionKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.operation);
    for (std::int32_t v : {k.a, k.b, k.c}) h = (h ^ static_cast<std::uint32_t>(v)) * 0x100000001B3ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

class Tape;
enum class StorePolicy;
std::vector<Tape> specializeTape(const Tape& tape, const std::vector<char>& known, const std::vector<double>& values,
                                 const std::vector<StorePolicy>& policies);

class Tape {
 public:
  int inputCount() const { return inputCount_; }
  int workSize() const { return inputCount_ + static_cast<int>(constants_.size() + instructions_.size()); }
  int instructionCount() const { return static_cast<int>(instructions_.size()); }
  const std::vector<int>& outputs() const { return outputs_; }  // slot of each output
  const std::vector<TapeInstruction>& instructions() const { return instructions_; }

  /// Sizes `work` and writes the constants; inputs are left for the caller.
  void initializeWork(std::vector<double>& work) const;
  /// Runs every instruction, then the stores; outputs are then at work[outputs()[k]].
  void evaluate(double* work) const;
  int storeCount() const { return static_cast<int>(stores_.size()); }
  /// The input slot each store writes, in order.
  std::vector<int> storeTargets() const {
    std::vector<int> targets;
    for (const Store& s : stores_) targets.push_back(s.target);
    return targets;
  }
  /// Copies the outputs into `values` (size outputs().size()).
  void gatherOutputs(const double* work, double* values) const {
    for (std::size_t k = 0; k < outputs_.size(); ++k) values[k] = work[outputs_[k]];
  }

 private:
  friend class TapeBuilder;
  friend std::vector<Tape> specializeTape(const Tape&, const std::vector<char>&, const std::vector<double>&, const std::vector<StorePolicy>&);
  int inputCount_ = 0;
  int firstInstructionSlot_ = 0;
  std::vector<double> constants_;
  std::vector<TapeInstruction> instructions_;
  std::vector<int> outputs_;
  // work[target] = work[source] after the instructions
  struct Store {
    int source, target;
  };
  std::vector<Store> stores_;
};

/// Maps a leaf (Variable, Parameter, Time) to its input slot.
using InputSlot = std::function<int(const ExpressionNode& leaf)>;

class TapeBuilder {
 public:
  TapeBuilder(int inputCount, InputSlot inputSlot);
  /// Adds an output; returns its index among the outputs.
  int addOutput(const Expression& e);
  /// Computes e and writes it into input slot `target` at that point of the tape.
  void addStore(int target, const Expression& e);
  Tape build();

 private:
  // Slots are numbered provisionally: inputs as they are, constants and instructions in
  // separate spaces, fixed up in build() once the number of constants is known.
  int slotOf(const Expression& e);
  int leafSlot(const ExpressionNode& leaf);
  int instructionSlot(const ExpressionNode& node, const int* argumentSlots);
  struct Frame {  // slotOf's walk: a node, the argument to visit next (counting down), the slots known
    const ExpressionNode* node;
    int next;
    int slots[3];
  };
  int inputCount_;
  InputSlot inputSlot_;
  std::vector<double> constants_;
  FlatHashMap<std::uint64_t, int> constantSlot_;
  std::vector<TapeInstruction> instructions_;
  FlatHashMap<InstructionKey, int, InstructionKeyHash> valueNumber_;
  // Keyed by node address; the outputs are kept alive so that an address is never reused
  // by a different node while the builder runs.
  FlatHashMap<const ExpressionNode*, int, AddressHash> memo_;
  std::vector<Expression> keepAlive_;
  std::vector<int> outputs_;
  std::vector<Tape::Store> stores_;  // source slots provisional until build()
  std::unordered_map<int, int> storedSlot_;  // stored input slot -> the stored value's slot
  std::vector<char> inputRead_;              // input slots some instruction or output read
  std::vector<Frame> frames_;  // slotOf's stack
};

}  // namespace acausim
