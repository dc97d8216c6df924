#include "acausim/engine/model/FlatSystem.h"

namespace acausim {

int FlatSystem::derivativeOf(int v) {
  if (variables[v].derivative >= 0) return variables[v].derivative;
  FlatVariable d;
  d.name = "der(" + variables[v].name + ")";
  d.component = variables[v].component;
  d.unit = variables[v].unit.empty() ? "" : variables[v].unit + "/s";
  d.nominal = variables[v].nominal;
  d.stateSelect = variables[v].stateSelect;
  d.derivativeOf = v;
  variables.push_back(std::move(d));
  const int index = static_cast<int>(variables.size()) - 1;
  variables[v].derivative = index;
  return index;
}

Expression FlatSystem::variable(int v) const { return makeLeaf(Operation::Variable, v); }

int FlatSystem::unknownCount() const {
  int n = 0;
  for (const auto& v : variables) n += v.derivativeOf < 0 ? 1 : 0;
  return n;
}

LeafNamer FlatSystem::namer() const {
  return [this](const ExpressionNode& n) -> std::string {
    if (n.operation == Operation::Variable && n.index >= 0 && n.index < static_cast<std::int64_t>(variables.size()))
      return variables[n.index].name;
    if (n.operation == Operation::Parameter && n.index >= 0 && n.index < static_cast<std::int64_t>(parameters.size()))
      return parameters[n.index].name;
    if (n.operation == Operation::Discrete && n.index >= 0 && n.index < static_cast<std::int64_t>(discretes.size()))
      return discretes[n.index].name;
    if (n.operation == Operation::Mode) return "relation#" + std::to_string(n.index);
    if (n.operation == Operation::SampleFlag) return "sample#" + std::to_string(n.index);
    std::string unknown = std::to_string(n.index);
    return unknown.insert(0, 1, '?');  // (not "?" + ...: GCC 12 -Wrestrict false positive)
  };
}

int FlatSystem::findVariable(const std::string& name) const {
  for (std::size_t i = 0; i < variables.size(); ++i)
    if (variables[i].name == name) return static_cast<int>(i);
  return -1;
}

int FlatSystem::findParameter(const std::string& name) const {
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace acausim
