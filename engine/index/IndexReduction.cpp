#include "acausim/engine/index/IndexReduction.h"

#include <algorithm>
#include <iterator>
#include <sstream>

#include "acausim/engine/expr/Differentiation.h"
#include "acausim/engine/expr/Transform.h"
#include "acausim/engine/model/ModelError.h"
#include "acausim/engine/index/Pantelides.h"

namespace acausim {

namespace {

// structureOf, with the incidence rows of the first equations given (they are known when the
// equations have not changed since they were computed).
structure::StructuralSystem structureWithRows(const FlatSystem& system, std::vector<std::vector<int>> firstRows) {
  structure::StructuralSystem s;
  const std::size_t n = system.variables.size();
  s.variableDerivative.assign(n, -1);
  s.variableAntiderivative.assign(n, -1);
  for (std::size_t v = 0; v < n; ++v) {
    s.variableDerivative[v] = system.variables[v].derivative;
    s.variableAntiderivative[v] = system.variables[v].derivativeOf;
  }
  s.equationDerivative.assign(system.equations.size(), -1);
  s.equationAntiderivative.assign(system.equations.size(), -1);
  LeafCollector collector;
  std::vector<std::int64_t> leaves;
  s.incidence = std::move(firstRows);
  s.incidence.reserve(system.equations.size());
  for (std::size_t e = 0; e < system.equations.size(); ++e) {
    if (e >= s.incidence.size()) {
      collector.collect(system.equations[e].residual, Operation::Variable, leaves);
      s.incidence.emplace_back(leaves.begin(), leaves.end());
    }
    const int from = system.equations[e].differentiatedFrom;
    if (from >= 0) {
      s.equationAntiderivative[e] = from;
      s.equationDerivative[from] = static_cast<int>(e);
    }
  }
  // A derivative variable that occurs in no equation (d/dt of a relation, say) does not make
  // its antiderivative a state: unlink it, highest derivatives first.
  std::vector<bool> occurs(n, false);
  for (const auto& row : s.incidence)
    for (int v : row) occurs[v] = true;
  for (int v = static_cast<int>(n) - 1; v >= 0; --v) {
    const int d = s.variableDerivative[v];
    if (d >= 0 && !occurs[d] && s.variableDerivative[d] < 0) {
      s.variableDerivative[v] = -1;
      s.variableAntiderivative[d] = -1;
    }
  }
  return s;
}

}  // namespace

structure::StructuralSystem structureOf(const FlatSystem& system) { return structureWithRows(system, {}); }

namespace {

std::string unmatchedMessage(const FlatSystem& system, const structure::StructuralSystem& s,
                             const std::vector<int>& unmatchedEquations, const structure::Matching& matching) {
  std::ostringstream m;
  m << "the model is structurally singular: no assignment of equations to unknowns exists";
  if (!unmatchedEquations.empty()) {
    m << ". Equations that no unknown is left for:";
    for (int e : unmatchedEquations)
      m << "\n  in '" << (system.equations[e].component.empty() ? "(model)" : system.equations[e].component) << "': "
        << system.equations[e].description;
  }
  std::vector<int> unmatchedVariables;
  // Only variables of the flat tables can be named (a structure grown past them is mapped
  // back by the caller).
  const int named = std::min(s.variableCount(), static_cast<int>(system.variables.size()));
  for (int v = 0; v < named; ++v)
    if (s.isHighestDerivative(v) && (v >= static_cast<int>(matching.variableToEquation.size()) || matching.variableToEquation[v] < 0))
      unmatchedVariables.push_back(v);
  if (!unmatchedVariables.empty()) {
    m << "\nUnknowns that no equation determines:";
    for (int v : unmatchedVariables) {
      // Report the user's variable, not an internal derivative name they did not write.
      int base = v;
      while (system.variables[base].derivativeOf >= 0 && system.variables[base].name.rfind("der(der(", 0) == 0)
        base = system.variables[base].derivativeOf;
      m << "\n  " << system.variables[base].name;
    }
  }
  m << "\nCheck those components for a missing or duplicated equation.";
  return m.str();
}

}  // namespace

IndexReducedSystem reduceIndex(FlatSystem system) {
  IndexReducedSystem out;
  structure::StructuralSystem s = structureOf(system);
  const int originalVariables = s.variableCount();
  const int originalEquations = s.equationCount();
  structure::PantelidesResult p = structure::pantelides(s);
  if (!p.success) {
    // `s` may have grown (the iteration limit stops Pantelides part-way) and no longer
    // matches the flat tables: name what is wrong on the original structure, with every
    // variable and derivative counted as an unknown (the matching Pantelides assumes).
    // (The system is unchanged so far: its structure is made again here rather than copied
    // before every Pantelides run for this path only.)
    const structure::StructuralSystem original = structureOf(system);
    const structure::Matching all = structure::maximumMatching(original, std::vector<bool>(original.variableCount(), true));
    throw StructurallySingularError(unmatchedMessage(system, original, p.unmatchedEquations, all));
  }

  // Mirror the derivative variables Pantelides created, in creation order.
  std::vector<int> flatOf(s.variableCount(), -1);
  for (int v = 0; v < originalVariables; ++v) flatOf[v] = v;
  for (int v = originalVariables; v < s.variableCount(); ++v) {
    const int anti = s.variableAntiderivative[v];
    flatOf[v] = system.derivativeOf(flatOf[anti]);
  }
  // Differentiate the equations symbolically, predecessors first.
  TimeDerivative differentiate([&](std::int64_t v) { return system.variable(system.derivativeOf(static_cast<int>(v))); });
  std::vector<int> flatEquation(s.equationCount(), -1);
  for (int e = 0; e < originalEquations; ++e) flatEquation[e] = e;
  for (int e = originalEquations; e < s.equationCount(); ++e) {
    const int from = flatEquation[s.equationAntiderivative[e]];
    FlatEquation d;
    d.component = system.equations[from].component;
    d.description = "d/dt of (" + system.equations[from].description + ")";
    d.differentiatedFrom = from;
    d.residual = differentiate(system.equations[from].residual);
    system.equations.push_back(d);
    flatEquation[e] = static_cast<int>(system.equations.size()) - 1;
    out.differentiatedEquations.push_back(flatEquation[e]);
  }
  // The real incidence (symbolic derivatives are often sparser than the structural superset)
  // and a fresh matching of it on the highest derivatives.
  // Only the highest-order equations (those not differentiated further) are matched, to the
  // highest derivatives; the lower-order ones are their integrals and constrain the states.
  // The original equations are unchanged, and so are their rows in `s` (Pantelides only
  // appends rows): they are taken over instead of collected again.
  std::vector<std::vector<int>> originalRows(std::make_move_iterator(s.incidence.begin()),
                                             std::make_move_iterator(s.incidence.begin() + originalEquations));
  out.structure = structureWithRows(system, std::move(originalRows));
  std::vector<bool> eligible(out.structure.variableCount());
  std::vector<bool> occurs(out.structure.variableCount(), false);
  for (const auto& row : out.structure.incidence)
    for (int v : row) occurs[v] = true;
  for (int v = 0; v < out.structure.variableCount(); ++v) eligible[v] = occurs[v] && out.structure.isHighestDerivative(v);
  structure::StructuralSystem highest = out.structure;
  for (int e = 0; e < highest.equationCount(); ++e)
    if (highest.equationDerivative[e] >= 0) highest.incidence[e].clear();
  out.matching = structure::maximumMatching(highest, eligible);
  std::vector<int> unmatched;
  for (int e = 0; e < highest.equationCount(); ++e)
    if (highest.equationDerivative[e] < 0 && out.matching.equationToVariable[e] < 0) unmatched.push_back(e);
  int highestVariables = 0;
  for (int v = 0; v < out.structure.variableCount(); ++v) highestVariables += eligible[v] ? 1 : 0;
  int highestEquations = 0;
  for (int e = 0; e < highest.equationCount(); ++e) highestEquations += highest.equationDerivative[e] < 0 ? 1 : 0;
  if (!unmatched.empty() || highestEquations != highestVariables) {
    throw StructurallySingularError(unmatchedMessage(system, out.structure, unmatched, out.matching));
  }
  out.index = structure::differentialIndex(out.structure, p);
  out.system = std::move(system);
  return out;
}

}  // namespace acausim
