#include "acausim/engine/compile/SymbolicJacobian.h"

#include "acausim/engine/expr/Gradient.h"

namespace acausim {

std::vector<JacobianEntry> symbolicJacobian(const FlatSystem& system) {
  std::vector<JacobianEntry> entries;
  GradientSweeper gradientOf(Operation::Variable);
  for (std::size_t e = 0; e < system.equations.size(); ++e) {
    // One reverse sweep per residual gives all of its partials (engine/expr/Gradient.h).
    for (auto& [variable, partial] : gradientOf(system.equations[e].residual))
      entries.push_back({static_cast<int>(e), static_cast<int>(variable), std::move(partial)});
  }
  return entries;
}

}  // namespace acausim
