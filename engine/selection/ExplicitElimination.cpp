#include "acausim/engine/selection/ExplicitElimination.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <span>
#include <string>
#include <tuple>
#include <unordered_set>
#include <stdexcept>

#include "acausim/engine/compile/TapeSpecialization.h"
#include "acausim/engine/expr/Transform.h"

namespace acausim {

namespace {

struct Entry {
  int column;    // full integrator unknown
  int position;  // in the full CSC values
};

double valueAt(const Expression& e, const std::vector<double>& parameters) {
  return evaluate(e, [&](const ExpressionNode& leaf) -> double {
    if (leaf.operation == Operation::Parameter) return parameters.at(static_cast<std::size_t>(leaf.index));
    throw std::logic_error("explicit elimination: a run-constant coefficient with a non-parameter leaf");
  });
}

// Lists per row in one array (compressed rows): count() each element's row, allocate(),
// then add() the elements; rows keep the order in which they were added.
template <class Element>
class CompressedRows {
 public:
  explicit CompressedRows(int rowCount) : start_(static_cast<std::size_t>(rowCount) + 1, 0) {}
  void count(int row) { ++start_[static_cast<std::size_t>(row) + 1]; }
  void allocate() {
    for (std::size_t r = 1; r < start_.size(); ++r) start_[r] += start_[r - 1];
    elements_.resize(static_cast<std::size_t>(start_.back()));
    fill_.assign(start_.begin(), start_.end() - 1);
  }
  void add(int row, const Element& element) { elements_[static_cast<std::size_t>(fill_[row]++)] = element; }
  std::span<const Element> operator[](int row) const {
    return {elements_.data() + start_[row], static_cast<std::size_t>(start_[row + 1] - start_[row])};
  }

 private:
  std::vector<int> start_, fill_;
  std::vector<Element> elements_;
};

// The distinct values of a concatenation of patterns, sorted: duplicates are dropped by a
// mark per value before the sort (the concatenations are several times longer than their
// unions: each eliminated unknown inherits the patterns of the ones it reads).
class PatternUnion {
 public:
  explicit PatternUnion(int values) : mark_(static_cast<std::size_t>(values), -1) {}
  std::vector<int> operator()(const std::vector<int>& values) {
    ++round_;
    std::vector<int> result;
    for (int v : values)
      if (mark_[v] != round_) {
        mark_[v] = round_;
        result.push_back(v);
      }
    std::sort(result.begin(), result.end());
    return result;
  }

 private:
  std::vector<long> mark_;
  long round_ = 0;
};

}  // namespace

std::shared_ptr<const ExplicitEliminationPlan> planExplicitElimination(const CompiledModel& model, const IntegratorLayout& full,
                                                                       const std::vector<double>& parameters) {
  auto plan = std::make_shared<ExplicitEliminationPlan>();
  ExplicitEliminationPlan& result = *plan;
  const int n = full.size;
  const int modelRows = full.modelEquations;
  const long long variableCount = model.variableCount();

  // Row-wise view of the full iteration matrix's pattern (compressed rows: one allocation,
  // not one per row, as this runs at the start of a model's first run).
  const CompressedRows<Entry> rows = [&] {
    CompressedRows<Entry> view(n);
    for (int p = 0; p < full.columnStart[n]; ++p) view.count(full.rowIndex[p]);
    view.allocate();
    for (int c = 0; c < n; ++c)
      for (int p = full.columnStart[c]; p < full.columnStart[c + 1]; ++p) view.add(full.rowIndex[p], {c, p});
    return view;
  }();

  // Forward sweep: an equation whose algebraic unknowns are all known but one can give that
  // one, if its coefficient is constant and nonzero.
  auto algebraic = [&](int c) { return !full.unknownIsDifferential[c]; };
  std::vector<int> unknownCount(static_cast<std::size_t>(n), 0);
  CompressedRows<int> rowsOfColumn(n);
  for (int r = 0; r < modelRows; ++r)
    for (const Entry& e : rows[r])
      if (algebraic(e.column)) {
        ++unknownCount[r];
        rowsOfColumn.count(e.column);
      }
  rowsOfColumn.allocate();
  for (int r = 0; r < modelRows; ++r)
    for (const Entry& e : rows[r])
      if (algebraic(e.column)) rowsOfColumn.add(e.column, r);
  std::vector<char> known(static_cast<std::size_t>(n), 0), used(static_cast<std::size_t>(n), 0);
  // Equations that read y' (directly, or through an unknown eliminated from y') give values
  // only as accurate as IDA's y', which its error test does not control; when a variable can
  // come from either kind (a contact force from its force law or from Newton's law m a = f),
  // the equation of states alone is taken first, and the other one stays a residual.
  std::vector<char> readsDerivative(model.system().equations.size(), 0), fromDerivative(static_cast<std::size_t>(n), 0);
  for (std::size_t k = 0; k < model.jacobian().size(); ++k)
    if (full.entryThroughDerivative[k]) readsDerivative[model.jacobian()[k].equation] = 1;
  // Variables the zero-crossing functions read. IDA's root finding evaluates them on its
  // interpolant, whose y' is only piecewise accurate (constant over a step right after a
  // restart): such a variable must not be computed from y', or its crossings chatter (a
  // stop's w > 0 switching back and forth at one instant). It stays an integrator unknown
  // unless an equation of states alone gives it.
  std::vector<char> watched(static_cast<std::size_t>(variableCount), 0);
  for (const auto& relation : model.events().relations)
    for (std::int64_t v : collectLeaves(relation.crossing, Operation::Variable)) watched[v] = 1;
  std::vector<int> eliminatedColumn, eliminatedRow, pivot;
  // Ready equations by priority: those of states alone before those reading y', then an
  // equation declared by the component that owns its variable (a force law before the
  // Newton equation of the body it acts on), then first come first served.
  struct Ready {
    int derived, foreign;
    long order;
    int row;
    bool operator<(const Ready& o) const { return std::tie(derived, foreign, order) > std::tie(o.derived, o.foreign, o.order); }
  };
  std::priority_queue<Ready> ready;
  long arrivals = 0;
  auto enqueue = [&](int r) {
    bool derived = readsDerivative[full.rowEquation[r]];
    int last = -1;
    for (const Entry& e : rows[r]) {
      if (known[e.column] && fromDerivative[e.column]) derived = true;
      if (algebraic(e.column) && !known[e.column]) last = e.column;
    }
    const bool foreign = last >= 0 && model.system().variables[full.unknownVariable[last]].component != model.system().equations[full.rowEquation[r]].component;
    ready.push({derived ? 1 : 0, foreign ? 1 : 0, arrivals++, r});
  };
  for (int r = 0; r < modelRows; ++r)
    if (unknownCount[r] == 1) enqueue(r);
  while (!ready.empty()) {
    const int r = ready.top().row;
    ready.pop();
    if (used[r] || unknownCount[r] != 1) continue;
    int column = -1, position = -1;
    bool derived = readsDerivative[full.rowEquation[r]];
    for (const Entry& e : rows[r]) {
      if (algebraic(e.column) && !known[e.column]) {
        column = e.column;
        position = e.position;
      } else if (known[e.column] && fromDerivative[e.column]) {
        derived = true;
      }
    }
    if (column < 0) continue;
    const int equation = full.rowEquation[r];
    const int variable = full.unknownVariable[column];
    if (derived && watched[variable]) continue;
    const int entry = model.jacobianEntry(equation, variable);
    if (entry < 0) continue;
    const Expression& coefficient = model.jacobian()[entry].value;
    if (!isRunConstant(coefficient)) continue;
    const double a = valueAt(coefficient, parameters);
    if (!(std::isfinite(a) && a != 0.0)) continue;
    used[r] = 1;
    known[column] = 1;
    fromDerivative[column] = derived ? 1 : 0;
    eliminatedColumn.push_back(column);
    eliminatedRow.push_back(r);
    pivot.push_back(position);
    result.variables.push_back(variable);
    result.equations.push_back(equation);
    for (int other : rowsOfColumn[column])
      if (--unknownCount[other] == 1 && !used[other]) enqueue(other);
  }
  if (eliminatedColumn.empty()) return nullptr;

  // The reduced layout: kept unknowns (columns) and rows, in their original order.
  std::vector<int> reducedColumn(static_cast<std::size_t>(n), -1), reducedRow(static_cast<std::size_t>(n), -1);
  std::vector<int> eliminatedIndex(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < eliminatedColumn.size(); ++k) eliminatedIndex[eliminatedColumn[k]] = static_cast<int>(k);
  IntegratorLayout& reduced = result.reduced;
  for (int c = 0; c < n; ++c) {
    if (known[c]) continue;
    reducedColumn[c] = static_cast<int>(reduced.unknownVariable.size());
    reduced.unknownVariable.push_back(full.unknownVariable[c]);
    reduced.unknownDerivative.push_back(full.unknownDerivative[c]);
    reduced.unknownIsDifferential.push_back(full.unknownIsDifferential[c]);
  }
  reduced.size = static_cast<int>(reduced.unknownVariable.size());
  std::vector<int> keptRows;
  for (int r = 0; r < modelRows; ++r)
    if (!used[r]) {
      reducedRow[r] = static_cast<int>(keptRows.size());
      keptRows.push_back(r);
      reduced.rowEquation.push_back(full.rowEquation[r]);
    }
  reduced.modelEquations = static_cast<int>(keptRows.size());
  for (std::size_t k = 0; k < full.orderReductions.size(); ++k) {
    const int r = modelRows + static_cast<int>(k);
    reducedRow[r] = static_cast<int>(keptRows.size());
    keptRows.push_back(r);
    reduced.orderReductions.push_back({reducedColumn[full.orderReductions[k].first], reducedColumn[full.orderReductions[k].second]});
  }
  if (static_cast<int>(keptRows.size()) != reduced.size)
    throw std::logic_error("explicit elimination: the reduced system is not square");

  // Patterns of X = J_EE^-1 J_ER, row by row in elimination order.
  PatternUnion patternUnion(reduced.size);
  const int eliminated = static_cast<int>(eliminatedColumn.size());
  std::vector<std::vector<int>> xPattern(static_cast<std::size_t>(eliminated));
  result.xStart.push_back(0);
  result.directStart.push_back(0);
  result.couplingStart.push_back(0);
  std::vector<int> columns;  // one concatenation of patterns at a time, its memory kept
  for (int k = 0; k < eliminated; ++k) {
    columns.clear();
    for (const Entry& e : rows[eliminatedRow[k]]) {
      if (e.column == eliminatedColumn[k]) continue;
      if (reducedColumn[e.column] >= 0) {
        columns.push_back(reducedColumn[e.column]);
        result.directPosition.push_back(e.position);
        result.directColumn.push_back(reducedColumn[e.column]);
      } else {
        const int j = eliminatedIndex[e.column];
        if (j < 0 || j >= k) throw std::logic_error("explicit elimination: an equation reads an unknown computed after it");
        columns.insert(columns.end(), xPattern[j].begin(), xPattern[j].end());
        result.couplingPosition.push_back(e.position);
        result.couplingIndex.push_back(j);
      }
    }
    xPattern[k] = patternUnion(columns);
    result.xColumns.insert(result.xColumns.end(), xPattern[k].begin(), xPattern[k].end());
    if (static_cast<long long>(result.xColumns.size()) > ExplicitEliminationPlan::kSchurLimit * static_cast<long long>(full.nonzeros())) {
      auto declined = std::make_shared<ExplicitEliminationPlan>();
      declined->declined = true;
      return declined;
    }
    result.xStart.push_back(static_cast<int>(result.xColumns.size()));
    result.directStart.push_back(static_cast<int>(result.directPosition.size()));
    result.couplingStart.push_back(static_cast<int>(result.couplingPosition.size()));
    result.pivotPosition.push_back(pivot[k]);
  }

  // Reduced rows: J_RR - J_RE X.
  std::vector<std::vector<int>> rowPattern(keptRows.size());
  result.rowDirectStart.push_back(0);
  result.rowCouplingStart.push_back(0);
  for (std::size_t i = 0; i < keptRows.size(); ++i) {
    columns.clear();
    for (const Entry& e : rows[keptRows[i]]) {
      if (reducedColumn[e.column] >= 0) {
        columns.push_back(reducedColumn[e.column]);
        result.rowDirectPosition.push_back(e.position);
        result.rowDirectColumn.push_back(reducedColumn[e.column]);
      } else {
        const int j = eliminatedIndex[e.column];
        columns.insert(columns.end(), xPattern[j].begin(), xPattern[j].end());
        result.rowCouplingPosition.push_back(e.position);
        result.rowCouplingIndex.push_back(j);
      }
    }
    rowPattern[i] = patternUnion(columns);
    result.rowDirectStart.push_back(static_cast<int>(result.rowDirectPosition.size()));
    result.rowCouplingStart.push_back(static_cast<int>(result.rowCouplingPosition.size()));
  }
  {
    long long reducedNonzeros = 0;
    for (const auto& pattern : rowPattern) reducedNonzeros += static_cast<long long>(pattern.size());
    if (reducedNonzeros > ExplicitEliminationPlan::kDensityLimit * static_cast<long long>(full.nonzeros())) {
      auto declined = std::make_shared<ExplicitEliminationPlan>();
      declined->declined = true;
      return declined;
    }
  }
  // Rows of X that the reduced matrix reads, directly or through later rows of X: the
  // others (for a chain, the positions and velocities, which no kept equation reads) are
  // skipped by reduceMatrix.
  {
    std::vector<char> needed(static_cast<std::size_t>(eliminated), 0);
    for (int j : result.rowCouplingIndex) needed[j] = 1;
    for (int k = eliminated - 1; k >= 0; --k)
      if (needed[k])
        for (int q = result.couplingStart[k]; q < result.couplingStart[k + 1]; ++q) needed[result.couplingIndex[q]] = 1;
    for (int k = 0; k < eliminated; ++k)
      if (needed[k]) result.neededRows.push_back(k);
  }
  // CSC of the reduced matrix (rows sorted within each column), and for every reduced-row
  // pattern entry its CSC position.
  reduced.columnStart.assign(static_cast<std::size_t>(reduced.size) + 1, 0);
  for (const auto& pattern : rowPattern)
    for (int c : pattern) ++reduced.columnStart[c + 1];
  for (int c = 0; c < reduced.size; ++c) reduced.columnStart[c + 1] += reduced.columnStart[c];
  reduced.rowIndex.assign(static_cast<std::size_t>(reduced.columnStart[reduced.size]), 0);
  std::vector<int> fill(reduced.columnStart.begin(), reduced.columnStart.end() - 1);
  result.rowTargetStart.push_back(0);
  for (std::size_t i = 0; i < rowPattern.size(); ++i) {
    for (int c : rowPattern[i]) {
      result.rowTargetColumn.push_back(c);
      result.rowTargetPosition.push_back(fill[c]);
      reduced.rowIndex[fill[c]++] = static_cast<int>(i);
    }
    result.rowTargetStart.push_back(static_cast<int>(result.rowTargetColumn.size()));
  }
  auto position = [&](int column, int row) {
    const auto begin = reduced.rowIndex.begin() + reduced.columnStart[column];
    const auto end = reduced.rowIndex.begin() + reduced.columnStart[column + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - reduced.rowIndex.begin());
  };
  for (std::size_t k = 0; k < reduced.orderReductions.size(); ++k) {
    const int row = reduced.modelEquations + static_cast<int>(k);
    reduced.orderReductionPositions.push_back({position(reduced.orderReductions[k].first, row), position(reduced.orderReductions[k].second, row)});
  }

  // The tape: v = -(F with v := 0) / a for each eliminated v in order, then the kept
  // residuals. Leaves of eliminated variables read their slots after the stores; a store
  // expression that read a variable stored later (possible only through a leaf whose
  // derivative cancelled to zero, so that it is missing from the pattern) would break the
  // tape's order, and then nothing is eliminated. Parameters stay inputs: the plan serves
  // any parameter values with nonzero pivots, and each run specializes the tape.
  const CompiledModel& m = model;
  TapeBuilder builder(model.inputCount(), [&m](const ExpressionNode& leaf) { return m.inputSlot(leaf); });
  TapeBuilder pivots(model.inputCount(), [&m](const ExpressionNode& leaf) { return m.inputSlot(leaf); });
  std::vector<int> order(static_cast<std::size_t>(variableCount), -1);
  for (int k = 0; k < eliminated; ++k) order[result.variables[k]] = k;
  // One pass over each residual: v := 0, and a check of the other variables read. One
  // Substitution, cleared per residual (each is rewritten on its own), keeps its memory.
  int variable = -1, storeIndex = 0;
  bool orderBroken = false;
  Substitution zeroTheUnknown([&](const Expression& leaf) -> std::optional<Expression> {
    if (leaf.operation() != Operation::Variable) return std::nullopt;
    if (leaf.index() == variable) return constant(0.0);
    if (order[leaf.index()] >= storeIndex) orderBroken = true;
    return std::nullopt;
  });
  for (int k = 0; k < eliminated; ++k) {
    variable = result.variables[k];
    storeIndex = k;
    const Expression& residual = model.system().equations[result.equations[k]].residual;
    const Expression& coefficient = model.jacobian()[model.jacobianEntry(result.equations[k], variable)].value;
    zeroTheUnknown.clear();
    const Expression rest = zeroTheUnknown(residual);
    if (orderBroken) return nullptr;
    builder.addStore(variable, -rest / coefficient);
    pivots.addOutput(coefficient);
  }
  for (int r : keptRows)
    if (r < modelRows) builder.addOutput(model.system().equations[full.rowEquation[r]].residual);
  result.tape = builder.build();
  result.pivotTape = pivots.build();
  return plan;
}

namespace {

// The memo key of a selection: the layout's unknowns and which of them are differential
// (everything the plan reads from the layout follows from these).
std::string selectionKey(const IntegratorLayout& full) {
  std::string key;
  key.reserve(static_cast<std::size_t>(full.size) * 5);
  for (int i = 0; i < full.size; ++i) {
    const int v = full.unknownVariable[i];
    key.append(reinterpret_cast<const char*>(&v), sizeof v);
    key.push_back(full.unknownIsDifferential[i] ? 'd' : 'a');
  }
  return key;
}

bool pivotsUsable(const CompiledModel& model, const ExplicitEliminationPlan& plan, const std::vector<double>& parameters) {
  if (plan.declined) return true;  // no pivots (and no tapes): the decision stands
  // the pivots read parameters only, so the variables' values do not matter
  for (double a : model.evaluate(plan.pivotTape, std::vector<double>(static_cast<std::size_t>(model.variableCount()), 0.0), parameters, 0.0))
    if (!(std::isfinite(a) && a != 0.0)) return false;
  return true;
}

}  // namespace

const std::vector<int>& ExplicitElimination::variables() const {
  static const std::vector<int> none;
  return plan_ ? plan_->variables : none;
}
const std::vector<int>& ExplicitElimination::equations() const {
  static const std::vector<int> none;
  return plan_ ? plan_->equations : none;
}

ExplicitElimination eliminateExplicitUnknowns(const CompiledModel& model, const IntegratorLayout& full,
                                              const std::vector<double>& parameters) {
  ExplicitElimination result;
  const std::string key = selectionKey(full);
  std::shared_ptr<const ExplicitEliminationPlan> plan = model.memo().find<ExplicitEliminationPlan>(key);
  if (plan && !pivotsUsable(model, *plan, parameters)) {
    plan = planExplicitElimination(model, full, parameters);  // for these parameters alone
  } else if (!plan) {
    // "Nothing to eliminate" is not memoized: at other parameter values a pivot that is
    // zero here may not be, and a plan that finds nothing is cheap (no tape is built).
    plan = planExplicitElimination(model, full, parameters);
    if (plan) plan = model.memo().insert(key, plan);
  }
  if (!plan || plan->declined) return result;
  result.plan_ = plan;
  std::vector<char> known;
  std::vector<double> inputs;
  model.parameterInputs(parameters, known, inputs);
  std::vector<Tape> tapes = specializeTape(plan->tape, known, inputs, {StorePolicy::Keep, StorePolicy::ForOutputsOnly});
  result.tape_ = std::move(tapes[0]);
  result.residualTape_ = std::move(tapes[1]);
  result.residualVariables_ = result.residualTape_.storeTargets();
  std::vector<int> equationOf(static_cast<std::size_t>(model.variableCount()), -1);
  for (std::size_t k = 0; k < plan->variables.size(); ++k) equationOf[plan->variables[k]] = plan->equations[k];
  for (int v : result.residualVariables_) result.residualEquations_.push_back(equationOf[v]);
  result.xValues.assign(plan->xColumns.size(), 0.0);
  result.accumulator.assign(static_cast<std::size_t>(plan->reduced.size), 0.0);
  return result;
}

void ExplicitElimination::reduceMatrix(const std::vector<double>& full, std::vector<double>& values, bool everyRow) const {
  const ExplicitEliminationPlan& p = *plan_;
  std::vector<double>& acc = accumulator;
  const int eliminated = static_cast<int>(p.variables.size());
  const int count = everyRow ? eliminated : static_cast<int>(p.neededRows.size());
  for (int index = 0; index < count; ++index) {
    const int k = everyRow ? index : p.neededRows[index];
    for (int t = p.xStart[k]; t < p.xStart[k + 1]; ++t) acc[p.xColumns[t]] = 0.0;
    for (int d = p.directStart[k]; d < p.directStart[k + 1]; ++d) acc[p.directColumn[d]] += full[p.directPosition[d]];
    for (int q = p.couplingStart[k]; q < p.couplingStart[k + 1]; ++q) {
      const double factor = full[p.couplingPosition[q]];
      const int j = p.couplingIndex[q];
      for (int t = p.xStart[j]; t < p.xStart[j + 1]; ++t) acc[p.xColumns[t]] -= factor * xValues[t];
    }
    const double a = full[p.pivotPosition[k]];
    for (int t = p.xStart[k]; t < p.xStart[k + 1]; ++t) xValues[t] = acc[p.xColumns[t]] / a;
  }
  values.assign(p.reduced.rowIndex.size(), 0.0);
  const int rows = static_cast<int>(p.rowTargetStart.size()) - 1;
  for (int i = 0; i < rows; ++i) {
    for (int t = p.rowTargetStart[i]; t < p.rowTargetStart[i + 1]; ++t) acc[p.rowTargetColumn[t]] = 0.0;
    for (int d = p.rowDirectStart[i]; d < p.rowDirectStart[i + 1]; ++d) acc[p.rowDirectColumn[d]] += full[p.rowDirectPosition[d]];
    for (int q = p.rowCouplingStart[i]; q < p.rowCouplingStart[i + 1]; ++q) {
      const double factor = full[p.rowCouplingPosition[q]];
      const int j = p.rowCouplingIndex[q];
      for (int t = p.xStart[j]; t < p.xStart[j + 1]; ++t) acc[p.xColumns[t]] -= factor * xValues[t];
    }
    for (int t = p.rowTargetStart[i]; t < p.rowTargetStart[i + 1]; ++t) values[p.rowTargetPosition[t]] = acc[p.rowTargetColumn[t]];
  }
}

bool substitutesThroughExponentials(const CompiledModel& model, const ExplicitElimination& elimination) {
  if (!elimination.active()) return false;
  std::unordered_set<const ExpressionNode*> visited;
  std::vector<const Expression*> stack;
  auto scan = [&](const Expression& root) {
    stack.assign(1, &root);
    while (!stack.empty()) {
      const Expression& e = *stack.back();
      stack.pop_back();
      if (!visited.insert(e.get()).second) continue;
      const Operation op = e.operation();
      const bool exponential = op == Operation::Exp || op == Operation::Log || (op == Operation::Power && !isRunConstant(e.argument(1)));
      if (exponential && !isRunConstant(e)) return true;
      for (std::size_t k = 0; k < e.argumentCount(); ++k) stack.push_back(&e.argument(k));
    }
    return false;
  };
  const IntegratorLayout& reduced = elimination.reduced();
  for (int r = 0; r < reduced.modelEquations; ++r)
    if (scan(model.system().equations[reduced.rowEquation[r]].residual)) return true;
  for (int e : elimination.residualEquations())
    if (scan(model.system().equations[e].residual)) return true;
  return false;
}

void ExplicitElimination::impliedUpdate(const double* d, std::vector<std::pair<int, double>>& changes, bool everyRow) const {
  changes.clear();
  if (!plan_) return;
  const ExplicitEliminationPlan& p = *plan_;
  const int count = everyRow ? static_cast<int>(p.variables.size()) : static_cast<int>(p.neededRows.size());
  for (int index = 0; index < count; ++index) {
    const int k = everyRow ? index : p.neededRows[index];
    double sum = 0.0;
    for (int t = p.xStart[k]; t < p.xStart[k + 1]; ++t) sum += xValues[t] * d[p.xColumns[t]];
    changes.emplace_back(k, -sum);
  }
}

}  // namespace acausim
