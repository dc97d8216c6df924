#include "acausim/engine/index/DerivativeDependencies.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include "acausim/engine/expr/Differentiation.h"
#include "acausim/engine/expr/Transform.h"

namespace acausim {

std::string DerivativeCombination::text() const {
  std::ostringstream s;
  s.precision(6);
  for (std::size_t k = 0; k < combined.size(); ++k) {
    if (k == 0) {
      s << "\"" << descriptions[k] << "\"";
      continue;
    }
    const double m = multiplierValues[k];
    s << (m < 0 ? " - " : " + ") << std::fabs(m) << " * \"" << descriptions[k] << "\"";
  }
  return s.str();
}

namespace {

constexpr int kPoints = 3;  // the default parameter values and two random sets
using Values = std::array<double, kPoints>;

// Parameter values at the defaults (point 0) and at two random points around them.
// Multiplicative perturbations keep the signs and magnitudes of physical parameters; a
// parameter that is zero by default is moved too, so a dependency that holds only while
// it is zero is not taken for an identity.
std::array<std::vector<double>, kPoints> parameterPoints(const FlatSystem& system) {
  const std::size_t n = system.parameters.size();
  std::array<std::vector<double>, kPoints> points;
  std::mt19937 generator(20240611u);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < kPoints; ++k) {
    std::vector<double> value(n, 0.0);
    std::vector<char> state(n, 0);  // 0 new, 1 in progress, 2 done
    std::vector<double> factor(n, 1.0), shift(n, 0.0);
    if (k > 0)
      for (std::size_t p = 0; p < n; ++p) {
        factor[p] = 1.0 + 0.25 * uniform(generator);
        shift[p] = 0.25 * uniform(generator);
      }
    std::function<double(int)> valueOf = [&](int p) -> double {
      if (state[p] == 2) return value[p];
      if (state[p] == 1) return NAN;  // a cycle: the model's own check reports it later
      state[p] = 1;
      const FlatParameter& q = system.parameters[p];
      // (a constant is its value, as evaluate() would give it, without a walk)
      double v = q.value.isConstant() ? q.value.constantValue() : evaluate(q.value, [&](const ExpressionNode& leaf) -> double {
        return leaf.operation == Operation::Parameter ? valueOf(static_cast<int>(leaf.index)) : NAN;
      });
      // Only parameters given as constants are moved; derived ones follow them.
      if (q.value.isConstant()) v = v == 0.0 ? shift[p] : v * factor[p];
      value[p] = v;
      state[p] = 2;
      return v;
    };
    for (std::size_t p = 0; p < n; ++p) valueOf(static_cast<int>(p));
    points[k] = std::move(value);
  }
  return points;
}

Values valuesOf(const Expression& e, const std::array<std::vector<double>, kPoints>& points) {
  Values v{};
  for (int k = 0; k < kPoints; ++k)
    v[k] = evaluate(e, [&](const ExpressionNode& leaf) -> double {
      return leaf.operation == Operation::Parameter ? points[k][leaf.index] : NAN;
    });
  return v;
}

// A matrix entry carried through the elimination: the symbolic value, its numbers at the
// three points, and the size of the terms it was computed from (for the zero test).
struct Entry {
  Expression value;
  Values numbers{};
  Values scale{};
};
using Row = std::map<int, Entry>;  // derivative variable -> coefficient

bool isZero(const Entry& e) {
  for (int k = 0; k < kPoints; ++k)
    if (!std::isfinite(e.numbers[k]) || !(std::fabs(e.numbers[k]) <= 1e-11 * e.scale[k])) return false;
  return true;
}

// row -= m * pivotRow, entry by entry; entries that vanish at all points are dropped.
void subtract(Row& row, const Row& pivotRow, const Entry& m, bool dropZeros) {
  for (const auto& [column, p] : pivotRow) {
    Entry& r = row[column];
    if (!r.value.get()) r.value = 0.0;
    r.value = r.value - m.value * p.value;
    for (int k = 0; k < kPoints; ++k) {
      const double term = m.numbers[k] * p.numbers[k];
      r.scale[k] = std::max({r.scale[k], std::fabs(term), std::fabs(m.numbers[k]) * p.scale[k]});
      r.numbers[k] -= term;
    }
    if (dropZeros && isZero(r)) row.erase(column);
  }
}

// Size of a maximum matching of the block's rows to its columns (simple augmenting paths:
// blocks are small).
int structuralRank(const std::vector<const Row*>& rows) {
  std::map<int, int> columnMatch;
  int size = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::map<int, bool> visited;
    std::function<bool(int)> augment = [&](int row) -> bool {
      for (const auto& [column, entry] : *rows[row]) {
        (void)entry;
        if (visited[column]) continue;
        visited[column] = true;
        auto found = columnMatch.find(column);
        if (found == columnMatch.end() || augment(found->second)) {
          columnMatch[column] = row;
          return true;
        }
      }
      return false;
    };
    if (augment(static_cast<int>(r))) ++size;
  }
  return size;
}

}  // namespace

DerivativeDependencies combineDependentDerivativeRows(FlatSystem system) {
  DerivativeDependencies result;
  const auto points = parameterPoints(system);
  const int equationCount = static_cast<int>(system.equations.size());

  // The rows that take part: equations affine in their derivatives with run-constant
  // coefficients.
  std::vector<Row> rows(equationCount);
  std::vector<char> candidate(equationCount, 0);
  LeafCollector collector;
  std::vector<std::int64_t> leaves;
  // partialDerivative(residual, Variable, seed), by one differentiator cleared per call
  std::int64_t seed = -1;
  Differentiator partial([&](const ExpressionNode& leaf) {
    return constant(leaf.operation == Operation::Variable && leaf.index == seed ? 1.0 : 0.0);
  });
  for (int e = 0; e < equationCount; ++e) {
    const Expression& residual = system.equations[e].residual;
    bool constant = true;
    Row row;
    collector.collect(residual, Operation::Variable, leaves);
    for (auto v : leaves) {
      if (system.variables[v].derivativeOf < 0) continue;
      seed = v;
      partial.clear();
      const Expression a = partial(residual);
      if (!isRunConstant(a)) {
        constant = false;
        break;
      }
      if (a.isConstant(0.0)) continue;
      Entry entry{a, valuesOf(a, points), {}};
      for (int k = 0; k < kPoints; ++k) entry.scale[k] = std::fabs(entry.numbers[k]);
      row[static_cast<int>(v)] = entry;
    }
    if (!constant || row.empty()) continue;
    rows[e] = std::move(row);
    candidate[e] = 1;
  }

  // Blocks: candidate rows connected through shared derivative columns (union-find).
  std::vector<int> parent(equationCount);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> root = [&](int e) { return parent[e] == e ? e : parent[e] = root(parent[e]); };
  std::map<int, int> firstRowOfColumn;
  for (int e = 0; e < equationCount; ++e) {
    if (!candidate[e]) continue;
    for (const auto& [column, entry] : rows[e]) {
      (void)entry;
      auto [at, inserted] = firstRowOfColumn.emplace(column, e);
      if (!inserted) parent[root(e)] = root(at->second);
    }
  }
  std::map<int, std::vector<int>> blocks;
  for (int e = 0; e < equationCount; ++e)
    if (candidate[e]) blocks[root(e)].push_back(e);

  for (const auto& [blockRoot, equations] : blocks) {
    (void)blockRoot;
    if (equations.size() < 2) continue;
    std::vector<const Row*> original;
    for (int e : equations) original.push_back(&rows[e]);
    const int structural = structuralRank(original);

    // Forward elimination in equation order; `combination[r]` says which multiple of each
    // original equation the reduced row r is.
    std::vector<Row> reduced;
    std::vector<Row> combination;  // keyed by equation index
    std::vector<std::pair<int, int>> pivots;  // (position in block, column)
    std::vector<int> dependent;
    for (std::size_t r = 0; r < equations.size(); ++r) {
      Row row = rows[equations[r]];
      Row combo;
      combo[equations[r]] = Entry{1.0, {1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}};
      for (const auto& [p, column] : pivots) {
        auto found = row.find(column);
        if (found == row.end()) continue;
        const Entry& pivot = reduced[p].at(column);
        Entry m{found->second.value / pivot.value, {}, {}};
        for (int k = 0; k < kPoints; ++k) m.numbers[k] = found->second.numbers[k] / pivot.numbers[k];
        subtract(row, reduced[p], m, true);
        row.erase(column);  // eliminated exactly
        subtract(combo, combination[p], m, false);
      }
      reduced.push_back(row);
      combination.push_back(combo);
      if (row.empty()) {
        dependent.push_back(static_cast<int>(r));
        continue;
      }
      // Partial pivoting: the entry largest at the default point, relative to its terms.
      int best = -1;
      double bestSize = -1;
      for (const auto& [column, entry] : row) {
        const double size = std::fabs(entry.numbers[0]);
        if (size > bestSize) {
          bestSize = size;
          best = column;
        }
      }
      pivots.emplace_back(static_cast<int>(r), best);
    }
    const int numeric = static_cast<int>(equations.size() - dependent.size());
    if (dependent.empty() || numeric >= structural) continue;

    for (int r : dependent) {
      const int target = equations[r];
      DerivativeCombination c;
      c.equation = target;
      // The replaced equation first, then the others in equation order.
      const Row& combo = combination[r];
      std::vector<int> order{target};
      for (const auto& [e, entry] : combo) {
        (void)entry;
        if (e != target) order.push_back(e);
      }
      Expression algebraic = 0.0;
      for (int e : order) {
        const Entry& m = combo.at(e);
        // r_e: the equation with its derivatives set to zero (exact: it is affine in them
        // with constant coefficients).
        const Expression rest = substitute(system.equations[e].residual, [&](const Expression& leaf) -> std::optional<Expression> {
          if (leaf.operation() == Operation::Variable && system.variables[leaf.index()].derivativeOf >= 0) return Expression(0.0);
          return std::nullopt;
        });
        // A multiplier with the same value at all three points does not depend on the
        // parameters (c1 / -c1): the constant itself, which keeps the equation readable.
        const bool constantMultiplier = std::fabs(m.numbers[1] - m.numbers[0]) <= 1e-14 * std::fabs(m.numbers[0]) &&
                                        std::fabs(m.numbers[2] - m.numbers[0]) <= 1e-14 * std::fabs(m.numbers[0]);
        const Expression multiplier = e == target ? Expression(1.0) : (constantMultiplier ? constant(m.numbers[0]) : m.value);
        algebraic = algebraic + multiplier * rest;
        c.combined.push_back(e);
        c.multipliers.push_back(multiplier);
        c.multiplierValues.push_back(e == target ? 1.0 : m.numbers[0]);
        c.descriptions.push_back(system.equations[e].description);
      }
      result.combinations.push_back(std::move(c));
      FlatEquation& replaced = system.equations[target];
      replaced.residual = algebraic;
      replaced.description = "algebraic part of " + result.combinations.back().text() + " (their der() terms cancel)";
    }
  }
  result.system = std::move(system);
  return result;
}

}  // namespace acausim
