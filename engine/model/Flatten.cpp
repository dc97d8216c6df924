#include "acausim/engine/model/Flatten.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "acausim/engine/expr/Differentiation.h"
#include "acausim/engine/expr/FlatHashMap.h"
#include "acausim/engine/expr/Transform.h"
#include "acausim/engine/model/ModelError.h"

namespace acausim {

namespace {

struct SymbolTarget {
  Operation kind;  // Variable or Parameter
  int index;
};

class Flattener {
 public:
  explicit Flattener(const Component& root) : root_(root) {}

  FlatSystem run() {
    reserve();
    declare(root_);
    Substitution substitution([this](const Expression& e) { return rewrite(e); });
    substitution_ = &substitution;
    for (std::size_t i = 0; i < parameterDefaults_.size(); ++i) {
      flat_.parameters[i].value = substitution(parameterDefaults_[i]);
      if (containsLeaf(flat_.parameters[i].value, Operation::Variable))
        throw ModelDefinitionError("parameter '" + flat_.parameters[i].name + "' depends on a variable; parameters may depend only on parameters");
    }
    for (std::size_t i = 0; i < startValues_.size(); ++i) {
      if (!startValues_[i]) continue;
      FlatVariable& v = flat_.variables[i];
      v.start = substitution(*startValues_[i]);
      v.hasStart = true;
      if (containsLeaf(v.start, Operation::Variable))
        throw ModelDefinitionError("start value of '" + v.name + "' depends on a variable; start values may depend only on parameters");
    }
    for (std::size_t i = 0; i < discreteStarts_.size(); ++i) {
      flat_.discretes[i].start = substitution(discreteStarts_[i]);
      if (containsLeaf(flat_.discretes[i].start, Operation::Variable) || containsLeaf(flat_.discretes[i].start, Operation::Discrete))
        throw ModelDefinitionError("start value of discrete '" + flat_.discretes[i].name + "' may depend only on parameters");
    }
    equations(root_, substitution);
    whens(root_, substitution);
    connections(root_);
    drawing(root_);
    return std::move(flat_);
  }

 private:
  // The tables' sizes counted first: growing them by doublings moved every variable (four
  // strings each) twice on average.
  void reserve() {
    std::size_t variables = 0, parameters = 0, discretes = 0, equations = 0, components = 0;
    std::vector<const Component*> pending{&root_};
    while (!pending.empty()) {
      const Component* c = pending.back();
      pending.pop_back();
      variables += c->variables().size();
      parameters += c->parameters().size();
      discretes += c->discretes().size();
      equations += c->equations().size();
      ++components;
      for (const auto& child : c->children()) pending.push_back(child.get());
    }
    // with room for derivative variables (der(x) in the equations adds them as it is met;
    // the built-in models have one for every five to eight variables)
    flat_.variables.reserve(variables + variables / 4);
    flat_.parameters.reserve(parameters);
    flat_.discretes.reserve(discretes);
    // a balanced model has as many equations (the connections' too) as unknowns
    flat_.equations.reserve(std::max(equations, variables));
    flat_.components.reserve(components);
    startValues_.reserve(variables);
    parameterDefaults_.reserve(parameters);
    discreteStarts_.reserve(discretes);
    symbols_.reserve(variables + parameters + discretes);
  }

  void declare(const Component& c) {
    // The path is made once per component (Component::path walks up to the root each time).
    const std::string path = c.path();
    const std::string prefix = path.empty() ? "" : path + ".";  // Component::prefix()
    ComponentCount count;
    count.path = path.empty() ? "(model)" : path;
    for (const auto& d : c.variables()) {
      FlatVariable v;
      v.name = prefix + d.name;
      v.component = path;
      v.unit = d.options.unit;
      v.description = d.options.description;
      v.fixed = d.options.fixed;
      v.nominal = d.options.nominal.value_or(1.0);
      v.hasNominal = d.options.nominal.has_value();
      v.min = d.options.min;
      v.max = d.options.max;
      v.stateSelect = d.options.stateSelect;
      v.flow = d.flow;
      declareSymbol(d.symbol, {Operation::Variable, static_cast<int>(flat_.variables.size())});
      flat_.variables.push_back(std::move(v));
      startValues_.push_back(d.options.start);
      ++count.variables;
      if (d.flow) ++count.connectorFlows;
    }
    for (const auto& d : c.parameters()) {
      FlatParameter p;
      p.name = prefix + d.name;
      p.component = path;
      p.unit = d.options.unit;
      p.description = d.options.description;
      p.min = d.options.min;
      p.max = d.options.max;
      declareSymbol(d.symbol, {Operation::Parameter, static_cast<int>(flat_.parameters.size())});
      flat_.parameters.push_back(std::move(p));
      parameterDefaults_.push_back(d.value);
    }
    for (const auto& d : c.discretes()) {
      FlatDiscrete q;
      q.name = prefix + d.name;
      q.component = path;
      q.unit = d.unit;
      q.description = d.description;
      declareSymbol(d.symbol, {Operation::Discrete, static_cast<int>(flat_.discretes.size())});
      flat_.discretes.push_back(std::move(q));
      discreteStarts_.push_back(d.start);
    }
    count.equations = static_cast<int>(c.equations().size());
    flat_.components.push_back(std::move(count));
    for (const auto& child : c.children()) declare(*child);
  }

  void declareSymbol(std::int64_t symbol, SymbolTarget target) {
    const auto [slot, inserted] = symbols_.insert(symbol, target);
    if (!inserted) *slot = target;  // the last declaration wins, as with a map's operator[]
  }

  std::optional<Expression> rewrite(const Expression& e) {
    if (e.operation() == Operation::Symbol) {
      const SymbolTarget* found = symbols_.find(e.index());
      if (!found)
        throw ModelDefinitionError(
            "an equation uses a variable that is not declared in this model (a symbol of another model instance?)");
      return makeLeaf(found->kind, found->index);
    }
    if (e.operation() == Operation::Pre) {
      const Expression inner = (*substitution_)(e.argument(0));
      if (inner.operation() == Operation::Variable) return makeLeaf(Operation::PreVariable, inner.index());
      if (inner.operation() == Operation::Discrete) return makeLeaf(Operation::PreDiscrete, inner.index());
      if (inner.operation() == Operation::Parameter || inner.isConstant()) return inner;
      throw ModelDefinitionError("pre() takes a variable, not an expression: pre(" + flat_.text(inner) + ")");
    }
    if (e.operation() == Operation::Derivative) {
      const Expression inner = (*substitution_)(e.argument(0));
      if (inner.operation() == Operation::Variable) return flat_.variable(flat_.derivativeOf(static_cast<int>(inner.index())));
      return timeDerivative(inner, [this](std::int64_t v) { return flat_.variable(flat_.derivativeOf(static_cast<int>(v))); });
    }
    return std::nullopt;
  }

  void equations(const Component& c, Substitution& substitution) {
    const std::string path = c.path();
    for (const auto& d : c.equations()) {
      FlatEquation e;
      // rhs first: der() on either side creates derivative variables in this order, which
      // numbers them (it is the order GCC gave `substitution(lhs) - substitution(rhs)`)
      const Expression rhs = substitution(d.equation.rhs);
      const Expression lhs = substitution(d.equation.lhs);
      e.residual = lhs - rhs;
      e.component = path;
      // "description: lhs = rhs" built in one string of the right size
      const std::string lhsText = flat_.text(lhs), rhsText = flat_.text(rhs);
      std::string text;
      text.reserve((d.description.empty() ? 0 : d.description.size() + 2) + lhsText.size() + 3 + rhsText.size());
      if (!d.description.empty()) {
        text += d.description;
        text += ": ";
      }
      text += lhsText;
      text += " = ";
      text += rhsText;
      e.description = std::move(text);
      flat_.equations.push_back(std::move(e));
    }
    for (const auto& child : c.children()) equations(*child, substitution);
  }

  void whens(const Component& c, Substitution& substitution) {
    for (const auto& w : c.whens()) {
      FlatWhen f;
      f.component = c.path();
      for (const auto& b : w.branches) {
        FlatWhen::Branch branch;
        branch.condition = substitution(b.condition);
        for (const auto& a : b.actions) {
          FlatWhen::Action action;
          action.kind = a.kind;
          action.message = a.message;
          action.value = substitution(a.value);
          if (a.kind != WhenAction::Kind::Terminate) {
            const Expression target = substitution(a.target);
            const Operation wanted = a.kind == WhenAction::Kind::Assign ? Operation::Discrete : Operation::Variable;
            if (target.operation() != wanted)
              throw ModelDefinitionError(std::string(a.kind == WhenAction::Kind::Assign ? "an assignment" : "reinit()") + " in a when-clause of '" +
                                         (c.path().empty() ? "(model)" : c.path()) + "' must target a " +
                                         (wanted == Operation::Discrete ? "discrete variable" : "continuous variable (a state)") +
                                         ", not " + flat_.text(target));
            action.target = static_cast<int>(target.index());
          }
          branch.actions.push_back(action);
        }
        f.branches.push_back(branch);
      }
      f.description = "when " + flat_.text(f.branches.front().condition);
      for (std::size_t i = 1; i < f.branches.size(); ++i) f.description += " elsewhen " + flat_.text(f.branches[i].condition);
      if (!w.description.empty()) f.description = w.description + ": " + f.description;
      flat_.whens.push_back(f);
    }
    for (const auto& child : c.children()) whens(*child, substitution);
  }

  // A picture is drawn from one result row: der() and pre() have no column there, and a
  // der() here would even add a derivative variable that no equation determines.
  void drawing(const Component& c) {
    const std::string where = c.path().empty() ? "(model)" : c.path();
    Substitution substitution([this, &where](const Expression& e) -> std::optional<Expression> {
      if (e.operation() == Operation::Derivative || e.operation() == Operation::Pre)
        throw ModelDefinitionError("the drawing of '" + where + "' uses " + (e.operation() == Operation::Pre ? "pre()" : "der()") +
                                   ": drawings may use variables, discretes, parameters and time only");
      return rewrite(e);
    });
    for (const auto& d : c.drawing()) {
      DrawingPrimitive p = d;
      for (auto& coordinate : p.coordinates) coordinate = substitution(coordinate);
      p.size = substitution(p.size);
      p.visible = substitution(p.visible);
      p.component = c.path();
      flat_.drawing.push_back(std::move(p));
    }
    for (const auto& child : c.children()) drawing(*child);
  }

  Expression member(const Connector& k, std::size_t i) {
    return (*substitution_)(k.members()[i].symbol);
  }

  // Connection sets per component, union-find over (connector, outside?) elements.
  void connections(const Component& c) {
    std::map<std::pair<const Connector*, bool>, int> element;
    std::vector<std::pair<const Connector*, bool>> elements;
    auto id = [&](const Connector* k) {
      const std::pair<const Connector*, bool> key{k, &k->owner() == &c};
      auto [it, inserted] = element.emplace(key, static_cast<int>(elements.size()));
      if (inserted) elements.push_back(key);
      return it->second;
    };
    std::vector<int> parent;
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const auto& k : c.connections()) {
      id(k.a);
      id(k.b);
    }
    parent.resize(elements.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (const auto& k : c.connections()) {
      const int a = find(id(k.a)), b = find(id(k.b));
      if (a != b) parent[a] = b;
    }
    std::map<int, std::vector<int>> sets;
    for (std::size_t i = 0; i < elements.size(); ++i) sets[find(static_cast<int>(i))].push_back(static_cast<int>(i));
    for (const auto& [rootElement, members] : sets) {
      (void)rootElement;
      // the members' paths once per set (Connector::path walks up to the root each time)
      std::vector<std::string> paths;
      for (int m : members) paths.push_back(elements[m].first->path());
      std::string names;
      for (const std::string& p : paths) names += (names.empty() ? "" : ", ") + p;
      const Connector& first = *elements[members.front()].first;
      for (std::size_t i = 0; i < first.members().size(); ++i) {
        const auto& memberInfo = first.members()[i];
        if (memberInfo.flow) {
          Expression sum = constant(0.0);
          for (int m : members) {
            const Expression f = member(*elements[m].first, i);
            sum = elements[m].second ? sum - f : sum + f;
          }
          addConnectionEquation(c, sum, "connect{" + names + "}: sum of " + memberInfo.name + " = 0");
        } else {
          const Expression p0 = member(first, i);
          for (std::size_t j = 1; j < members.size(); ++j) {
            const Connector& other = *elements[members[j]].first;
            addConnectionEquation(c, member(other, i) - p0,
                                  "connect{" + names + "}: " + paths[j] + "." + memberInfo.name + " = " + paths[0] + "." + memberInfo.name);
          }
        }
      }
    }
    for (const auto& child : c.children()) {
      for (const auto& k : child->connectors()) {
        if (element.count({k.get(), false})) continue;
        for (std::size_t i = 0; i < k->members().size(); ++i)
          if (k->members()[i].flow)
            addConnectionEquation(*child, member(*k, i), "unconnected flow " + k->path() + "." + k->members()[i].name + " = 0");
      }
      connections(*child);
    }
    if (&c == &root_) {
      // nothing outside the root connects its connectors: their flows are zero
      for (const auto& k : c.connectors())
        for (std::size_t i = 0; i < k->members().size(); ++i)
          if (k->members()[i].flow)
            addConnectionEquation(c, member(*k, i), "unconnected flow " + k->path() + "." + k->members()[i].name + " = 0");
    }
  }

  void addConnectionEquation(const Component& c, const Expression& residual, std::string description) {
    FlatEquation e;
    e.residual = residual;
    e.component = c.path();
    e.description = std::move(description);
    flat_.equations.push_back(e);
  }

  const Component& root_;
  FlatSystem flat_;
  FlatHashMap<std::int64_t, SymbolTarget> symbols_;
  std::vector<Expression> parameterDefaults_;
  std::vector<std::optional<Expression>> startValues_;
  std::vector<Expression> discreteStarts_;
  Substitution* substitution_ = nullptr;
};

}  // namespace

FlatSystem flatten(const Component& root) { return Flattener(root).run(); }

}  // namespace acausim
