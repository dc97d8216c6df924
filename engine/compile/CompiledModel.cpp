#include "acausim/engine/compile/CompiledModel.h"

#include <algorithm>
#include <chrono>
#include <string_view>
#include <unordered_map>

#include "acausim/engine/compile/EventExtraction.h"
#include "acausim/engine/expr/Transform.h"
#include "acausim/engine/model/Flatten.h"
#include "acausim/engine/model/BalanceCheck.h"
#include "acausim/engine/index/IndexReduction.h"

namespace acausim {

namespace {
double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

int CompiledModel::inputSlot(const ExpressionNode& leaf) const {
  const int i = static_cast<int>(leaf.index);
  switch (leaf.operation) {
    case Operation::Variable: return i;
    case Operation::Parameter: return parameterSlot(i);
    case Operation::Time: return timeSlot();
    case Operation::Discrete: return discreteSlot(i);
    case Operation::PreVariable: return preVariableSlot(i);
    case Operation::PreDiscrete: return preDiscreteSlot(i);
    case Operation::Mode: return modeSlot(i);
    case Operation::SampleFlag: return sampleSlot(i);
    case Operation::Initial: return initialSlot();
    default: return -1;
  }
}

void CompiledModel::loadDiscreteState(std::vector<double>& work, const DiscreteState& s) const {
  for (int d = 0; d < discreteCount(); ++d) work[discreteSlot(d)] = s.discretes[d];
  for (int v = 0; v < variableCount() && v < static_cast<int>(s.preVariables.size()); ++v) work[preVariableSlot(v)] = s.preVariables[v];
  for (int d = 0; d < discreteCount(); ++d) work[preDiscreteSlot(d)] = s.preDiscretes[d];
  for (int k = 0; k < relationCount(); ++k) work[modeSlot(k)] = s.modes[k];
  for (int k = 0; k < sampleCount(); ++k) work[sampleSlot(k)] = s.samples[k];
  work[initialSlot()] = s.initial;
}

DiscreteState CompiledModel::initialDiscreteState(const std::vector<double>& variables, const std::vector<double>& parameters,
                                                  double time) const {
  DiscreteState s;
  auto leafValue = [&](const ExpressionNode& n) -> double {
    return n.operation == Operation::Parameter ? parameters[n.index] : 0.0;
  };
  for (const auto& d : system().discretes) s.discretes.push_back(acausim::evaluate(d.start, leafValue));
  s.preDiscretes = s.discretes;
  s.preVariables = variables;
  s.samples.assign(sampleCount(), 0.0);
  s.modes.assign(relationCount(), 0.0);
  if (relationCount() > 0) {
    std::vector<double> work;
    crossingTape().initializeWork(work);
    loadInputs(work, variables, parameters, time);
    loadDiscreteState(work, s);
    crossingTape().evaluate(work.data());
    for (int k = 0; k < relationCount(); ++k)
      s.modes[k] = relationHolds(events().relations[k].operation, work[crossingTape().outputs()[k]]) ? 1.0 : 0.0;
  }
  return s;
}

void CompiledModel::loadParametersAndTime(std::vector<double>& work, const std::vector<double>& parameters, double time) const {
  for (int p = 0; p < parameterCount(); ++p) work[parameterSlot(p)] = parameters[p];
  work[timeSlot()] = time;
}

void CompiledModel::parameterInputs(const std::vector<double>& parameters, std::vector<char>& known,
                                    std::vector<double>& values) const {
  known.assign(static_cast<std::size_t>(inputCount()), 0);
  values.assign(static_cast<std::size_t>(inputCount()), 0.0);
  for (int p = 0; p < parameterCount(); ++p) {
    known[parameterSlot(p)] = 1;
    values[parameterSlot(p)] = parameters.at(static_cast<std::size_t>(p));
  }
}

void CompiledModel::loadInputs(std::vector<double>& work, const std::vector<double>& variables, const std::vector<double>& parameters,
                               double time) const {
  std::copy(variables.begin(), variables.begin() + variableCount(), work.begin());
  loadParametersAndTime(work, parameters, time);
}

std::vector<double> CompiledModel::evaluate(const Tape& tape, const std::vector<double>& variables,
                                            const std::vector<double>& parameters, double time) const {
  std::vector<double> work;
  tape.initializeWork(work);
  loadInputs(work, variables, parameters, time);
  tape.evaluate(work.data());
  std::vector<double> outputs(tape.outputs().size());
  tape.gatherOutputs(work.data(), outputs.data());
  return outputs;
}

CompiledModel::CompiledModel(CompiledModelParts parts) : parts_(std::move(parts)) {
  variableOccurs_.assign(variableCount(), false);
  for (const auto& row : parts_.structure.incidence)
    for (int v : row) variableOccurs_[v] = true;
  jacobianEntryIndex_.reserve(parts_.jacobian.size());
  for (std::size_t k = 0; k < parts_.jacobian.size(); ++k)
    jacobianEntryIndex_.insert(static_cast<long long>(parts_.jacobian[k].equation) * variableCount() + parts_.jacobian[k].variable,
                               static_cast<int>(k));
}

namespace {

// The tape input slot of a leaf for a system with these counts (the layout of
// CompiledModel::inputSlot, before the model exists).
struct InputLayout {
  int variables, parameters, discretes, relations, samples;
  int slot(const ExpressionNode& leaf) const {
    const int i = static_cast<int>(leaf.index);
    const int time = variables + parameters, discrete = time + 1, preVariable = discrete + discretes,
              preDiscrete = preVariable + variables, mode = preDiscrete + discretes, sample = mode + relations,
              initial = sample + samples;
    switch (leaf.operation) {
      case Operation::Variable: return i;
      case Operation::Parameter: return variables + i;
      case Operation::Time: return time;
      case Operation::Discrete: return discrete + i;
      case Operation::PreVariable: return preVariable + i;
      case Operation::PreDiscrete: return preDiscrete + i;
      case Operation::Mode: return mode + i;
      case Operation::SampleFlag: return sample + i;
      case Operation::Initial: return initial;
      default: return -1;
    }
  }
  int count() const { return 2 * variables + parameters + 1 + 2 * discretes + relations + samples + 1; }
};

}  // namespace

std::shared_ptr<const CompiledModel> compileModel(const Component& root, const CompileOptions& options) {
  CompiledModelParts parts;
  CompiledModelParts* model = &parts;
  model->name = options.name;
  CompileStatistics& stats = model->statistics;

  auto clock = std::chrono::steady_clock::now();
  FlatSystem flat = flatten(root);
  stats.flatVariables = flat.unknownCount();
  stats.flatEquations = static_cast<int>(flat.equations.size());
  checkBalance(flat);
  const FlatDrawing drawing = takeDrawing(flat);
  // Output columns in declaration order: every base variable the user declared.
  std::vector<std::string> declared;
  declared.reserve(flat.variables.size());
  for (const auto& v : flat.variables)
    if (v.derivativeOf < 0) declared.push_back(v.name);
  stats.flattenSeconds = secondsSince(clock);

  clock = std::chrono::steady_clock::now();
  AliasResult aliasResult;
  if (options.eliminateAliases) {
    aliasResult = eliminateAliases(std::move(flat));  // the flat graph is freed as the stage returns
  } else {
    aliasResult.system = std::move(flat);
  }
  stats.aliasVariablesRemoved = static_cast<int>(aliasResult.aliases.size());
  stats.reducedVariables = aliasResult.system.unknownCount();
  stats.reducedEquations = static_cast<int>(aliasResult.system.equations.size());
  stats.aliasSeconds = secondsSince(clock);

  clock = std::chrono::steady_clock::now();
  DerivativeDependencies dependencies = combineDependentDerivativeRows(std::move(aliasResult.system));
  model->derivativeCombinations = std::move(dependencies.combinations);
  IndexReducedSystem reduced = reduceIndex(std::move(dependencies.system));
  model->system = std::move(reduced.system);
  model->structure = std::move(reduced.structure);
  model->matching = std::move(reduced.matching);
  model->differentiatedEquations = std::move(reduced.differentiatedEquations);
  model->differentialIndex = reduced.index;
  model->aliases = std::move(aliasResult.aliases);
  stats.augmentedVariables = static_cast<int>(model->system.variables.size());
  stats.augmentedEquations = static_cast<int>(model->system.equations.size());
  stats.indexReductionSeconds = secondsSince(clock);

  clock = std::chrono::steady_clock::now();
  model->events = extractEvents(model->system);
  stats.eventSeconds = secondsSince(clock);

  clock = std::chrono::steady_clock::now();
  model->jacobian = symbolicJacobian(model->system);
  stats.jacobianEntries = static_cast<int>(model->jacobian.size());
  stats.jacobianSeconds = secondsSince(clock);

  clock = std::chrono::steady_clock::now();
  const InputLayout layout{static_cast<int>(model->system.variables.size()), static_cast<int>(model->system.parameters.size()),
                           static_cast<int>(model->system.discretes.size()), static_cast<int>(model->events.relations.size()),
                           static_cast<int>(model->events.samples.size())};
  auto slot = [&layout](const ExpressionNode& leaf) { return layout.slot(leaf); };
  const int inputCount = layout.count();
  {
    TapeBuilder b(inputCount, slot);
    for (const auto& e : model->system.equations) b.addOutput(e.residual);
    model->residualTape = b.build();
  }
  {
    TapeBuilder b(inputCount, slot);
    for (const auto& j : model->jacobian) b.addOutput(j.value);
    model->jacobianTape = b.build();
  }
  {
    TapeBuilder b(inputCount, slot);
    // Keyed by views of the names in the system and the aliases, which stay put while the
    // maps live (no copy of every name; the last of equal names wins, as assignment would).
    FlatHashMap<std::string_view, int, std::hash<std::string_view>> variableIndex(model->system.variables.size());
    for (std::size_t v = 0; v < model->system.variables.size(); ++v) {
      const auto [at, inserted] = variableIndex.insert(model->system.variables[v].name, static_cast<int>(v));
      if (!inserted) *at = static_cast<int>(v);
    }
    FlatHashMap<std::string_view, const AliasVariable*, std::hash<std::string_view>> aliasIndex(model->aliases.size());
    for (const auto& a : model->aliases) {
      const auto [at, inserted] = aliasIndex.insert(a.variable.name, &a);
      if (!inserted) *at = &a;
    }
    model->outputs.reserve(declared.size() + model->system.discretes.size());
    for (auto& name : declared) {
      if (const int* found = variableIndex.find(name)) {
        const int v = *found;
        b.addOutput(model->system.variable(v));
        model->outputs.push_back({std::move(name), model->system.variables[v].unit});
        continue;
      }
      if (const AliasVariable* const* alias = aliasIndex.find(name)) {
        b.addOutput((*alias)->value);
        model->outputs.push_back({std::move(name), (*alias)->variable.unit});
      }
    }
    for (int d = 0; d < static_cast<int>(model->system.discretes.size()); ++d) {
      b.addOutput(makeLeaf(Operation::Discrete, d));
      model->outputs.push_back({model->system.discretes[d].name, model->system.discretes[d].unit});
    }
    model->outputTape = b.build();
    if (!drawing.primitives.empty()) {  // (drawingOverColumns of no primitives is none)
      std::vector<std::string> columns;
      columns.reserve(model->outputs.size());
      for (const auto& c : model->outputs) columns.push_back(c.name);
      model->drawing = drawingOverColumns(drawing, columns);
    }
  }
  {
    TapeBuilder b(inputCount, slot);
    for (const auto& r : model->events.relations) b.addOutput(r.crossing);
    model->crossingTape = b.build();
  }
  {
    TapeBuilder conditions(inputCount, slot), actions(inputCount, slot);
    for (const auto& w : model->system.whens)
      for (const auto& branch : w.branches) {
        conditions.addOutput(branch.condition);
        for (const auto& a : branch.actions) actions.addOutput(a.value);
      }
    model->conditionTape = conditions.build();
    model->actionTape = actions.build();
  }
  stats.residualInstructions = model->residualTape.instructionCount();
  stats.jacobianInstructions = model->jacobianTape.instructionCount();
  stats.tapeSeconds = secondsSince(clock);
  auto compiled = std::make_shared<const CompiledModel>(std::move(parts));
  if (compiled->inputCount() != inputCount) throw std::logic_error("compileModel: tape input layout disagrees with CompiledModel's");
  return compiled;
}

}  // namespace acausim
