#include "acausim/engine/model/Drawing.h"

#include <string_view>

#include "acausim/engine/expr/FlatHashMap.h"
#include "acausim/engine/expr/Transform.h"
#include "acausim/engine/model/FlatSystem.h"
#include "acausim/engine/model/ModelError.h"

namespace acausim {

const char* drawingShapeName(DrawingShape shape) {
  switch (shape) {
    case DrawingShape::Segment: return "segment";
    case DrawingShape::Dot: return "dot";
    case DrawingShape::Circle: return "circle";
    case DrawingShape::Line: return "line";
  }
  return "?";
}

int drawingCoordinateCount(DrawingShape shape) {
  switch (shape) {
    case DrawingShape::Segment: return 4;
    case DrawingShape::Dot:
    case DrawingShape::Circle: return 2;
    case DrawingShape::Line: return 3;
  }
  return 0;
}

FlatDrawing takeDrawing(FlatSystem& flat) {
  FlatDrawing d;
  d.primitives = std::move(flat.drawing);
  flat.drawing.clear();
  if (d.primitives.empty()) return d;
  // Only the names the primitives use are kept: their leaves are renumbered into the
  // compact tables (a long chain's drawing reads a few of its many variables).
  FlatHashMap<std::int64_t, int> variable, discrete;
  const LeafRewriter compact = [&](const Expression& e) -> std::optional<Expression> {
    if (e.operation() == Operation::Variable) {
      const auto [at, inserted] = variable.insert(e.index(), static_cast<int>(d.variableNames.size()));
      if (inserted) d.variableNames.push_back(flat.variables.at(static_cast<std::size_t>(e.index())).name);
      return makeLeaf(Operation::Variable, *at);
    }
    if (e.operation() == Operation::Discrete) {
      const auto [at, inserted] = discrete.insert(e.index(), static_cast<int>(d.discreteNames.size()));
      if (inserted) d.discreteNames.push_back(flat.discretes.at(static_cast<std::size_t>(e.index())).name);
      return makeLeaf(Operation::Discrete, *at);
    }
    return std::nullopt;
  };
  // Each expression rewritten on its own, as substitute() would, by one Substitution
  // cleared in between (one callback and one memo's memory for the whole drawing).
  Substitution substitution(compact);
  auto rewritten = [&](const Expression& e) {
    substitution.clear();
    return substitution(e);
  };
  for (auto& p : d.primitives) {
    for (auto& c : p.coordinates) c = rewritten(c);
    p.size = rewritten(p.size);
    p.visible = rewritten(p.visible);
  }
  return d;
}

std::vector<DrawingPrimitive> drawingOverColumns(const FlatDrawing& drawing, const std::vector<std::string>& columns) {
  if (drawing.primitives.empty()) return {};
  // views of the column names (`columns` outlives the map); the first of equal names wins,
  // as emplace would
  FlatHashMap<std::string_view, int, std::hash<std::string_view>> column(columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) column.insert(columns[k], static_cast<int>(k));
  std::vector<DrawingPrimitive> out;
  out.reserve(drawing.primitives.size());
  const DrawingPrimitive* current = nullptr;  // the primitive being rewritten, for messages
  auto where = [&] { return current->component.empty() ? std::string("(model)") : current->component; };
  auto toColumn = [&](const std::string& name) {
    const int* found = column.find(name);
    if (!found) throw ModelDefinitionError("the drawing of '" + where() + "' uses '" + name + "', which is not a result column");
    return makeLeaf(Operation::Variable, *found);
  };
  // Each expression rewritten on its own, as substitute() would, by one Substitution
  // cleared in between.
  Substitution substitution([&](const Expression& e) -> std::optional<Expression> {
    switch (e.operation()) {
      case Operation::Variable: return toColumn(drawing.variableNames.at(static_cast<std::size_t>(e.index())));
      case Operation::Discrete: return toColumn(drawing.discreteNames.at(static_cast<std::size_t>(e.index())));
      case Operation::Parameter:
      case Operation::Time:
      case Operation::Constant: return std::nullopt;
      default:
        throw ModelDefinitionError("the drawing of '" + where() + "' uses " + operationName(e.operation()) +
                                   ", which a result row does not hold");
    }
  });
  auto rewritten = [&](const Expression& e) {
    substitution.clear();
    return substitution(e);
  };
  for (const auto& p : drawing.primitives) {
    current = &p;
    DrawingPrimitive q = p;
    for (auto& coordinate : q.coordinates) coordinate = rewritten(coordinate);
    q.size = rewritten(q.size);
    q.visible = rewritten(q.visible);
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace acausim
