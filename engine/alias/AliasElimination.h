#pragma once
// Stage 3: alias elimination. Connections and interface components produce many equations
// of the forms a = b, a = -b and a = constant (a parameter expression); each removes one
// unknown and one equation before the expensive stages run. Removed variables are kept as
// expressions of the remaining ones so results still report them by name.
//
// Derivative variables are never eliminated (der(x) = v stays an equation: it carries the
// state structure), but an eliminated variable's derivative follows it: if a = -b then
// der(a) = -der(b). Two variables that both have fixed start values are not merged, so that
// the initialization still sees (and checks) both conditions.

#include <string>
#include <vector>

#include "acausim/engine/model/FlatSystem.h"

namespace acausim {

struct AliasVariable {
  FlatVariable variable;  // name, unit, description of the removed variable
  Expression value;       // in terms of the reduced system's variables and parameters
};

struct AliasResult {
  FlatSystem system;                  // the reduced system
  std::vector<AliasVariable> aliases; // the removed (non-derivative) variables
  int removedEquations = 0;
};

/// Takes the system by value: its equations, parameters and names move into the result
/// (pass an rvalue, as the compiler does, to spare the copy).
AliasResult eliminateAliases(FlatSystem system);

}  // namespace acausim
