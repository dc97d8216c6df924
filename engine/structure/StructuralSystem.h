#pragma once
// The structure of a flattened DAE as plain integers: which variables each equation
// contains, and which variable/equation is the time derivative of which.
//
// Everything in engine/structure works on this table only (no expressions, no names), so
// the graph algorithms (matching, Pantelides, dummy derivatives, BLT) can be tested on
// textbook graphs and stay independent of the symbolic layer.
//
// In a flattened DAE der(x) is a variable of its own: variableDerivative[x] is its index.
// A "derivative chain" is x -> der(x) -> der(der(x)) ...; only the last member of a chain
// (the highest derivative) is an unknown for matching, the others are state candidates
// (Pantelides 1988, section 3: the highest derivatives are the "variables" of the
// extended system).

#include <algorithm>
#include <utility>
#include <vector>

namespace acausim::structure {

namespace detail {
// True when following `forward` from every chain start (backward[i] < 0) reaches each index
// exactly once, i.e. the derivative links contain no cycle.
inline bool chainsAreAcyclic(const std::vector<int>& forward, const std::vector<int>& backward) {
  std::size_t reached = 0;
  for (std::size_t i = 0; i < forward.size(); ++i) {
    if (backward[i] >= 0) continue;
    for (int k = static_cast<int>(i); k >= 0 && reached <= forward.size(); k = forward[k]) ++reached;
  }
  return reached == forward.size();
}
}  // namespace detail

// A DAE's structure: equations x variables incidence, plus the derivative chains.
// Variable indices 0..variableCount()-1; equation indices 0..equationCount()-1.
struct StructuralSystem {
  std::vector<std::vector<int>> incidence;   // per equation: sorted unique variable indices it contains
  std::vector<int> variableDerivative;       // variable -> index of the variable that is its time derivative, or -1
  std::vector<int> variableAntiderivative;   // inverse of variableDerivative, or -1
  std::vector<int> equationDerivative;       // equation -> index of the equation that is its time derivative, or -1
  std::vector<int> equationAntiderivative;   // inverse, or -1

  int variableCount() const { return static_cast<int>(variableDerivative.size()); }
  int equationCount() const { return static_cast<int>(incidence.size()); }

  // Appends a variable with no derivative links, returns its index.
  int addVariable() {
    variableDerivative.push_back(-1);
    variableAntiderivative.push_back(-1);
    return variableCount() - 1;
  }

  // Appends an equation with no derivative links; the variable list is sorted and made
  // unique here so callers can pass it in any order. Returns the equation's index.
  int addEquation(std::vector<int> variables) {
    std::sort(variables.begin(), variables.end());
    variables.erase(std::unique(variables.begin(), variables.end()), variables.end());
    incidence.push_back(std::move(variables));
    equationDerivative.push_back(-1);
    equationAntiderivative.push_back(-1);
    return equationCount() - 1;
  }

  // Returns variableDerivative[variable], creating the derivative variable (and both links)
  // if it does not exist yet.
  int derivativeOf(int variable) {
    if (variableDerivative[variable] >= 0) return variableDerivative[variable];
    const int derivative = addVariable();
    variableDerivative[variable] = derivative;
    variableAntiderivative[derivative] = variable;
    return derivative;
  }

  bool isHighestDerivative(int v) const { return variableDerivative[v] < 0; }

  // Number of antiderivative steps to the base variable (x: 0, der(x): 1, der(der(x)): 2).
  int variableLevel(int v) const {
    int level = 0;
    for (int a = variableAntiderivative[v]; a >= 0; a = variableAntiderivative[a]) ++level;
    return level;
  }

  // Number of times the original equation was differentiated to obtain e.
  int equationLevel(int e) const {
    int level = 0;
    for (int a = equationAntiderivative[e]; a >= 0; a = equationAntiderivative[a]) ++level;
    return level;
  }

  // True when every per-variable and per-equation table has the right size, every
  // incidence row is sorted, unique and in range, and the derivative links are mutual
  // inverses. The algorithms check this once up front and reject malformed input.
  bool isConsistent() const {
    const int n = variableCount();
    const int m = equationCount();
    if (static_cast<int>(variableAntiderivative.size()) != n) return false;
    if (static_cast<int>(equationDerivative.size()) != m) return false;
    if (static_cast<int>(equationAntiderivative.size()) != m) return false;
    for (const auto& row : incidence) {
      for (std::size_t k = 0; k < row.size(); ++k) {
        if (row[k] < 0 || row[k] >= n) return false;
        if (k > 0 && row[k - 1] >= row[k]) return false;
      }
    }
    for (int v = 0; v < n; ++v) {
      const int d = variableDerivative[v];
      if (d < -1 || d >= n || (d >= 0 && variableAntiderivative[d] != v)) return false;
      const int a = variableAntiderivative[v];
      if (a < -1 || a >= n || (a >= 0 && variableDerivative[a] != v)) return false;
    }
    for (int e = 0; e < m; ++e) {
      const int d = equationDerivative[e];
      if (d < -1 || d >= m || (d >= 0 && equationAntiderivative[d] != e)) return false;
      const int a = equationAntiderivative[e];
      if (a < -1 || a >= m || (a >= 0 && equationDerivative[a] != e)) return false;
    }
    // Mutual inverses can still form a cycle (x -> y -> x); walking every chain from its
    // base must reach every index exactly once, otherwise variableLevel() would not end.
    return detail::chainsAreAcyclic(variableDerivative, variableAntiderivative) &&
           detail::chainsAreAcyclic(equationDerivative, equationAntiderivative);
  }
};

}  // namespace acausim::structure
