#include "acausim/engine/alias/AliasElimination.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <unordered_map>

#include "acausim/engine/expr/Differentiation.h"
#include "acausim/engine/expr/FlatHashMap.h"
#include "acausim/engine/expr/NodeSearch.h"
#include "acausim/engine/expr/Transform.h"
#include "acausim/engine/model/ModelError.h"

namespace acausim {

namespace {

// residual = sum coefficient_i * variable_i + offset, offset free of variables.
struct LinearForm {
  // sorted by variable: a few terms, so a vector rather than a tree node per term
  std::vector<std::pair<int, double>> coefficients;
  Expression offset = constant(0.0);
  double& coefficient(int variable) {
    auto at = std::lower_bound(coefficients.begin(), coefficients.end(), variable,
                               [](const std::pair<int, double>& term, int v) { return term.first < v; });
    if (at == coefficients.end() || at->first != variable) at = coefficients.insert(at, {variable, 0.0});
    return at->second;
  }
  void clear() {
    coefficients.clear();
    offset = constant(0.0);
  }
};

// Whether a sub-graph contains a Variable leaf (engine/expr/NodeSearch.h): linearForm asks it
// at every level of its descent, and a sum over the whole model, such as a total energy,
// would otherwise be walked once per level.
bool isVariable(Operation operation) { return operation == Operation::Variable; }

bool linearForm(const Expression& e, double scale, LinearForm& form, NodeSearch& hasVariable, int budget = 64) {
  if (budget <= 0) return false;
  if (!hasVariable(e)) {
    form.offset = form.offset + scale * e;
    return true;
  }
  switch (e.operation()) {
    case Operation::Variable: form.coefficient(static_cast<int>(e.index())) += scale; return true;
    case Operation::Add:
      return linearForm(e.argument(0), scale, form, hasVariable, budget - 1) && linearForm(e.argument(1), scale, form, hasVariable, budget - 1);
    case Operation::Subtract:
      return linearForm(e.argument(0), scale, form, hasVariable, budget - 1) && linearForm(e.argument(1), -scale, form, hasVariable, budget - 1);
    case Operation::Negate: return linearForm(e.argument(0), -scale, form, hasVariable, budget - 1);
    case Operation::Multiply:
      if (e.argument(0).isConstant()) return linearForm(e.argument(1), scale * e.argument(0).constantValue(), form, hasVariable, budget - 1);
      if (e.argument(1).isConstant()) return linearForm(e.argument(0), scale * e.argument(1).constantValue(), form, hasVariable, budget - 1);
      return false;
    default: return false;
  }
}

bool linearForm(const Expression& e, double scale, LinearForm& form) {
  NodeSearch hasVariable(isVariable, NodeSearch::Roots::CallerKeeps);  // `e` keeps its nodes alive
  return linearForm(e, scale, form, hasVariable);
}

// c * b + a (productFirst) or a + c * b, the very expression those operators build, without
// building c * b when b is a constant: then c * b folds to the constant c * value(b), and the
// sum folds too (a constant) or simplifies to a (a product of 0). Most aliases have the
// offset 0, and this is on the path of every one.
Expression addScaled(double c, const Expression& b, const Expression& a, bool productFirst) {
  if (!b.isConstant()) return productFirst ? c * b + a : a + c * b;
  const double product = c * b.constantValue();
  if (a.isConstant()) return constant(productFirst ? product + a.constantValue() : a.constantValue() + product);
  if (product == 0.0) return a;  // x + 0 and 0 + x are x (for either zero)
  return productFirst ? constant(product) + a : a + constant(product);
}

// variable = sign * representative + offset; representative -1 means "a constant".
struct AliasLink {
  int representative;
  double sign = 1.0;
  Expression offset = constant(0.0);
};

int keepScore(const FlatVariable& v) {
  int score = static_cast<int>(v.stateSelect) * 100;
  if (v.fixed) score += 50;
  if (v.derivative >= 0) score += 40;
  if (!v.flow) score += 10;
  int dots = 0;
  for (char c : v.name) dots += c == '.';
  score -= std::min(dots, 9);
  return score;
}

}  // namespace

AliasResult eliminateAliases(FlatSystem input) {
  const int n = static_cast<int>(input.variables.size());
  std::vector<AliasLink> link(n);
  for (int i = 0; i < n; ++i) link[i].representative = i;
  // The variables' attributes as the merging below changes them (moved out of the input:
  // a copy of every variable cost more than the rest of this loop). The removed variables
  // are reported with their attributes as declared, so a variable's declared attributes are
  // kept aside before the merging first changes them.
  std::vector<int> derivativeOf(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) derivativeOf[v] = input.variables[v].derivativeOf;
  std::vector<FlatVariable> attributes = std::move(input.variables);
  std::unordered_map<int, FlatVariable> declared;
  auto changing = [&](int v) -> FlatVariable& {
    if (!declared.count(v)) declared.emplace(v, attributes[v]);
    return attributes[v];
  };
  // resolve: variable = sign * root + offset (root = -1 for constant)
  std::function<AliasLink(int)> resolve = [&](int v) -> AliasLink {
    if (link[v].representative == v) return {v, 1.0, constant(0.0)};
    if (link[v].representative < 0) return link[v];
    const AliasLink up = resolve(link[v].representative);
    link[v] = {up.representative, link[v].sign * up.sign, addScaled(link[v].sign, up.offset, link[v].offset, true)};
    return link[v];
  };

  std::vector<bool> removedEquation(input.equations.size(), false);
  int removed = 0;
  // One memo of variable occurrence for all residuals: `input` keeps their nodes alive, and
  // a node shared by several residuals is walked once.
  NodeSearch hasVariable(isVariable, NodeSearch::Roots::CallerKeeps);
  LinearForm form, factor;  // factor: sorted by representative, as a map would be
  std::vector<std::pair<int, double>> terms, roots;  // kept from one equation to the next
  for (std::size_t k = 0; k < input.equations.size(); ++k) {
    form.clear();
    if (!linearForm(input.equations[k].residual, 1.0, form, hasVariable)) continue;
    terms.clear();
    for (const auto& [v, c] : form.coefficients)
      if (c != 0.0) terms.push_back({v, c});
    if (terms.empty() || terms.size() > 2) continue;
    bool eligible = true;
    for (const auto& [v, c] : terms)
      eligible = eligible && derivativeOf[v] < 0 && std::fabs(c) == 1.0;
    if (!eligible) continue;
    // Express the equation over representatives: sum factor_r * root_r + rest = 0.
    factor.coefficients.clear();
    Expression rest = form.offset;
    for (const auto& [v, c] : terms) {
      const AliasLink r = resolve(v);
      rest = addScaled(c, r.offset, rest, false);  // rest + c * r.offset
      if (r.representative >= 0) factor.coefficient(r.representative) += c * r.sign;
    }
    roots.clear();
    for (const auto& [root, f] : factor.coefficients)
      if (f != 0.0) roots.push_back({root, f});
    if (roots.size() == 1) {
      // f*root + rest = 0  ->  root = -rest/f  (a constant alias)
      const auto [root, f] = roots[0];
      if (attributes[root].fixed) continue;  // keep the equation: the initialization checks both
      link[root] = {-1, 1.0, -(1.0 / f) * rest};
    } else if (roots.size() == 2) {
      const auto [A, factorA] = roots[0];
      const auto [B, factorB] = roots[1];
      if (std::fabs(factorA) != 1.0 || std::fabs(factorB) != 1.0) continue;
      FlatVariable& va = attributes[A];
      FlatVariable& vb = attributes[B];
      if (va.fixed && vb.fixed) continue;
      const bool keepA = keepScore(va) > keepScore(vb) || (keepScore(va) == keepScore(vb) && A < B);
      const int eliminated = keepA ? B : A, kept = keepA ? A : B;
      // factorA*A + factorB*B + rest = 0
      const double sign = keepA ? -factorA / factorB : -factorB / factorA;
      const Expression offset = keepA ? -(1.0 / factorB) * rest : -(1.0 / factorA) * rest;
      const FlatVariable& ve = attributes[eliminated];
      const FlatVariable& vk = attributes[kept];
      if (ve.fixed && !vk.fixed) {  // carry the initial condition over: kept = (start - offset)/sign
        FlatVariable& changed = changing(kept);
        changed.fixed = true;
        changed.start = (ve.start - offset) * (1.0 / sign);
        changed.hasStart = true;
      } else if (!vk.hasStart && ve.hasStart) {
        FlatVariable& changed = changing(kept);
        changed.start = (ve.start - offset) * (1.0 / sign);
        changed.hasStart = true;
      }
      if (ve.stateSelect > vk.stateSelect) changing(kept).stateSelect = ve.stateSelect;
      link[eliminated] = {kept, sign, offset};
    } else {
      continue;  // 0 = constant (redundant or inconsistent): left for the solver to report
    }
    removedEquation[k] = true;
    ++removed;
  }

  // Build the reduced system: kept base variables first, derivatives created as needed.
  AliasResult result;
  FlatSystem& out = result.system;
  out.parameters = std::move(input.parameters);
  out.discretes = std::move(input.discretes);
  out.components = std::move(input.components);
  std::vector<int> newIndex(n, -1);
  out.variables.reserve(static_cast<std::size_t>(n));  // the kept variables and their derivatives, at most n
  for (int v = 0; v < n; ++v) {
    if (derivativeOf[v] >= 0 || link[v].representative != v) continue;
    newIndex[v] = static_cast<int>(out.variables.size());
    out.variables.push_back(std::move(attributes[v]));  // map() below reads the attributes of derivatives only
    out.variables.back().derivative = -1;
    out.variables.back().derivativeOf = -1;
  }
  std::vector<std::optional<Expression>> mapped(n);
  std::function<Expression(int)> map = [&](int v) -> Expression {
    if (mapped[v]) return *mapped[v];
    Expression e;
    const int oldDerivativeOf = derivativeOf[v];
    if (oldDerivativeOf >= 0) {
      const Expression base = map(oldDerivativeOf);
      if (base.operation() == Operation::Variable) {
        const int k = static_cast<int>(base.index());
        const bool fresh = out.variables[k].derivative < 0;
        const int d = out.derivativeOf(k);
        if (fresh) {  // keep the user's attributes of der(x)
          const std::string name = out.variables[d].name;
          const int keepDerivativeOf = out.variables[d].derivativeOf;
          out.variables[d] = attributes[v];
          out.variables[d].name = name;
          out.variables[d].derivativeOf = keepDerivativeOf;
          out.variables[d].derivative = -1;
        }
        e = out.variable(d);
      } else {
        e = timeDerivative(base, [&](std::int64_t k) { return out.variable(out.derivativeOf(static_cast<int>(k))); });
      }
    } else {
      const AliasLink r = resolve(v);
      if (r.representative < 0) e = r.offset;
      else e = r.sign * out.variable(newIndex[r.representative]) + r.offset;
    }
    mapped[v] = e;
    return e;
  };
  // pre(v) follows v: the same alias expression over pre() of the kept variables.
  Substitution toPre([&](const Expression& leaf) -> std::optional<Expression> {
    if (leaf.operation() == Operation::Variable) return makeLeaf(Operation::PreVariable, leaf.index());
    return std::nullopt;
  });
  Substitution substitution([&](const Expression& leaf) -> std::optional<Expression> {
    if (leaf.operation() == Operation::Variable) return map(static_cast<int>(leaf.index()));
    if (leaf.operation() == Operation::PreVariable) return toPre(map(static_cast<int>(leaf.index())));
    return std::nullopt;
  });
  out.equations.reserve(input.equations.size() - static_cast<std::size_t>(removed));
  for (std::size_t k = 0; k < input.equations.size(); ++k) {
    if (removedEquation[k]) continue;
    FlatEquation e = std::move(input.equations[k]);
    e.residual = substitution(e.residual);
    out.equations.push_back(std::move(e));
  }
  // A variable's name (a kept base variable's attributes have moved to `out`).
  auto nameOf = [&](int v) -> const std::string& { return newIndex[v] >= 0 ? out.variables[newIndex[v]].name : attributes[v].name; };
  // When-clauses: expressions follow the substitution; reinit(v, value) of an eliminated
  // v = s*w + o becomes reinit(w, (value - o)/s).
  for (FlatWhen& w : input.whens) {
    FlatWhen copy = std::move(w);
    for (auto& b : copy.branches) {
      b.condition = substitution(b.condition);
      for (auto& a : b.actions) {
        a.value = substitution(a.value);
        if (a.kind != WhenAction::Kind::Reinit) continue;
        const Expression target = map(a.target);
        LinearForm form;
        if (!linearForm(target, 1.0, form) || form.coefficients.size() != 1 || std::fabs(form.coefficients.begin()->second) != 1.0)
          throw ModelDefinitionError("reinit(" + nameOf(a.target) + ", ...) in '" + (copy.component.empty() ? "(model)" : copy.component) +
                                     "': the variable is fixed by the equations (it is " + out.text(target) + "), it cannot be re-initialized");
        const double s = form.coefficients.begin()->second;
        a.target = form.coefficients.begin()->first;
        a.value = (a.value - form.offset) * (1.0 / s);
      }
    }
    out.whens.push_back(std::move(copy));
  }
  // Start values are parameter expressions: unaffected. Report removed base variables.
  result.aliases.reserve(static_cast<std::size_t>(n) - std::min(static_cast<std::size_t>(n), out.variables.size()));
  for (int v = 0; v < n; ++v) {
    if (derivativeOf[v] >= 0 || newIndex[v] >= 0) continue;
    const Expression value = map(v);
    const auto original = declared.find(v);
    result.aliases.emplace_back();  // filled in place: a FlatVariable moved once, not twice
    result.aliases.back().variable = original != declared.end() ? std::move(original->second) : std::move(attributes[v]);
    result.aliases.back().value = value;
  }
  result.removedEquations = removed;
  return result;
}

}  // namespace acausim
