#pragma once
// User-facing errors. Every message names what is at fault (component, variable, equation,
// parameter) in the user's own hierarchical names, and says what to do next where it can.
// Broken internal invariants are not ModelErrors: they throw std::logic_error.

#include <stdexcept>
#include <string>

namespace acausim {

/// Base of every error caused by the model or the user's input.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Wrong use of the modelling API: bad connect(), duplicate names, foreign symbols.
class ModelDefinitionError : public ModelError {
 public:
  using ModelError::ModelError;
};

/// Equation and unknown counts differ.
class UnbalancedModelError : public ModelError {
 public:
  using ModelError::ModelError;
};

/// No assignment of equations to unknowns exists, even after index reduction.
class StructurallySingularError : public ModelError {
 public:
  using ModelError::ModelError;
};

/// Unknown parameter name, bad value, bad option.
class ParameterError : public ModelError {
 public:
  using ModelError::ModelError;
};

/// No consistent initial point could be found.
class InitializationError : public ModelError {
 public:
  using ModelError::ModelError;
};

/// The integrator failed (or produced NaN) during the run.
class SimulationError : public ModelError {
 public:
  using ModelError::ModelError;
};

}  // namespace acausim
