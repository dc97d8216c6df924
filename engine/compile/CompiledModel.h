#pragma once
// The immutable product of the compiler: the index-reduced system, its structure, the
// symbolic Jacobian and the tapes that evaluate them. Nothing in here changes during a
// simulation, so one CompiledModel serves any number of simulations on any number of
// threads (each simulation owns its state: solve/Simulation.h).

#include <memory>
#include <string>
#include <vector>

#include "engine/compile/SymbolicJacobian.h"
#include "engine/compile/Tape.h"
#include "engine/model/Component.h"
#include "engine/model/FlatSystem.h"
#include "engine/structure/Matching.h"
#include "engine/structure/StructuralSystem.h"
#include "engine/transform/AliasElimination.h"

namespace acausim {

/// Counts and timings of the compilation, for `describe` and the benchmarks.
struct CompileStatistics {
  int flatVariables = 0;      // unknowns after flattening (derivatives not counted)
  int flatEquations = 0;
  int aliasVariablesRemoved = 0;
  int reducedVariables = 0;   // unknowns after alias elimination
  int reducedEquations = 0;
  int augmentedVariables = 0; // all variables after index reduction, derivatives included
  int augmentedEquations = 0;
  int jacobianEntries = 0;    // nonzeros of dF/dv over all variables
  int residualInstructions = 0;
  int jacobianInstructions = 0;
  double flattenSeconds = 0, aliasSeconds = 0, indexReductionSeconds = 0, jacobianSeconds = 0, tapeSeconds = 0;
  double totalSeconds() const { return flattenSeconds + aliasSeconds + indexReductionSeconds + jacobianSeconds + tapeSeconds; }
};

/// A result column: a variable of the reduced system or an eliminated alias, by name.
struct OutputColumn {
  std::string name;
  std::string unit;
};

struct CompiledModel {
  std::string name;
  FlatSystem system;                        // augmented, index-reduced system
  structure::StructuralSystem structure;    // its integer structure (derivative links authoritative)
  structure::Matching matching;             // highest-order equations -> highest derivatives
  std::vector<int> differentiatedEquations; // equations index reduction created
  int index = 0;                            // differential index before reduction
  std::vector<AliasVariable> aliases;
  std::vector<JacobianEntry> jacobian;      // symbolic dF/dv entries
  std::vector<bool> variableOccurs;         // variable appears in some equation

  // Input layout shared by all tapes: variables, then parameters, then time.
  int variableCount() const { return static_cast<int>(system.variables.size()); }
  int parameterCount() const { return static_cast<int>(system.parameters.size()); }
  int parameterSlot(int p) const { return variableCount() + p; }
  int timeSlot() const { return variableCount() + parameterCount(); }
  int inputCount() const { return timeSlot() + 1; }
  /// Writes parameter values and time into a tape work array (any of the three tapes).
  void loadParametersAndTime(std::vector<double>& work, const std::vector<double>& parameters, double time) const;
  /// Writes all variable values too (size variableCount()).
  void loadInputs(std::vector<double>& work, const std::vector<double>& variables, const std::vector<double>& parameters,
                  double time) const;
  /// Runs a tape once at the given point and returns its outputs (slow path: allocates).
  std::vector<double> evaluate(const Tape& tape, const std::vector<double>& variables, const std::vector<double>& parameters,
                               double time) const;

  Tape residualTape;                        // outputs: one residual per equation
  Tape jacobianTape;                        // outputs: one value per jacobian entry
  Tape outputTape;                          // outputs: one value per output column
  std::vector<OutputColumn> outputs;
  CompileStatistics statistics;
};

struct CompileOptions {
  std::string name = "model";
  bool eliminateAliases = true;
};

/// The pipeline: flatten -> balance check -> alias elimination -> index reduction ->
/// symbolic Jacobian -> tapes. Throws ModelError subclasses on bad models.
std::shared_ptr<const CompiledModel> compileModel(const Component& root, const CompileOptions& options = {});

}  // namespace acausim
