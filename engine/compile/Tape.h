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
// A tape may also store values into input slots as it runs (TapeBuilder::addStore): later
// instructions that read that input see the stored value. The explicit elimination of the
// integrator (engine/solve/ExplicitElimination.h) computes eliminated variables this way,
// in order, before the residuals that read them. A store must come before every
// instruction that reads its slot (the builder's caller guarantees it), since value
// numbering would otherwise merge a read before the store with one after it.

#include <cstdint>
#include <functional>
#include <map>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "engine/expr/Expression.h"
#include "engine/expr/ScalarOperation.h"

namespace acausim {

struct TapeInstruction {
  Operation operation;
  std::int32_t a, b, c;  // argument slots (unused ones are 0)
};

class Tape {
 public:
  int inputCount() const { return inputCount_; }
  int workSize() const { return inputCount_ + static_cast<int>(constants_.size() + instructions_.size()); }
  int instructionCount() const { return static_cast<int>(instructions_.size()); }
  const std::vector<int>& outputs() const { return outputs_; }  // slot of each output
  const std::vector<TapeInstruction>& instructions() const { return instructions_; }

  /// Sizes `work` and writes the constants; inputs are left for the caller.
  void initializeWork(std::vector<double>& work) const;
  /// Runs every instruction (and store); outputs are then at work[outputs()[k]].
  void evaluate(double* work) const {
    double* out = work + firstInstructionSlot_;
    if (stores_.empty()) {
      for (const TapeInstruction& i : instructions_) *out++ = applyOperation(i.operation, work[i.a], work[i.b], work[i.c]);
      return;
    }
    const TapeInstruction* next = instructions_.data();
    for (const Store& s : stores_) {
      for (const TapeInstruction* end = instructions_.data() + s.afterInstructions; next < end; ++next)
        *out++ = applyOperation(next->operation, work[next->a], work[next->b], work[next->c]);
      work[s.target] = work[s.source];
    }
    for (const TapeInstruction* end = instructions_.data() + instructions_.size(); next < end; ++next)
      *out++ = applyOperation(next->operation, work[next->a], work[next->b], work[next->c]);
  }
  int storeCount() const { return static_cast<int>(stores_.size()); }
  /// Copies the outputs into `values` (size outputs().size()).
  void gatherOutputs(const double* work, double* values) const {
    for (std::size_t k = 0; k < outputs_.size(); ++k) values[k] = work[outputs_[k]];
  }

 private:
  friend class TapeBuilder;
  int inputCount_ = 0;
  int firstInstructionSlot_ = 0;
  std::vector<double> constants_;
  std::vector<TapeInstruction> instructions_;
  std::vector<int> outputs_;
  // work[target] = work[source] once the first afterInstructions instructions have run
  struct Store {
    int afterInstructions, source, target;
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
  int inputCount_;
  InputSlot inputSlot_;
  std::vector<double> constants_;
  std::map<std::uint64_t, int> constantSlot_;
  std::vector<TapeInstruction> instructions_;
  std::map<std::tuple<int, int, int, int>, int> valueNumber_;
  // Keyed by node address; the outputs are kept alive so that an address is never reused
  // by a different node while the builder runs.
  std::unordered_map<const ExpressionNode*, int> memo_;
  std::vector<Expression> keepAlive_;
  std::vector<int> outputs_;
  std::vector<Tape::Store> stores_;  // source slots provisional until build()
};

}  // namespace acausim
