#pragma once
// The models acausim can run by name. A model is a function that builds a component tree
// (only from components/ and the engine's modelling API), default run settings, and an
// optional function that condenses a run's results into named summary figures.
//
// Structural parameters (like the number of links of a chain) change the equations
// themselves; they are passed to `build` and compiled once per value. All other
// parameters are the component tree's own and are overridden at run time.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/SummaryJson.h"
#include "engine/model/Component.h"
#include "engine/solve/ParameterValues.h"
#include "engine/solve/ResultSink.h"
#include "engine/solve/Simulation.h"

namespace acausim::models {

struct StructuralParameter {
  std::string name;
  double defaultValue;
  std::string description;
  double min = 1;
  double max = 1e6;
  bool integer = true;
};

using StructuralValues = std::map<std::string, double>;

struct ModelDefinition {
  std::string name;
  std::string description;
  std::vector<StructuralParameter> structuralParameters;
  std::function<std::unique_ptr<Component>(const StructuralValues&)> build;
  SimulationOptions defaults;
  /// Fills summary.figures / summary.flags from the results of a completed run.
  std::function<void(const ResultTable& results, const ParameterValues& parameters, RunSummary& summary)> summarize;
};

/// All registered models, in listing order.
const std::vector<ModelDefinition>& registry();
/// The model of that name, or nullptr.
const ModelDefinition* findModel(const std::string& name);
/// Structural values with defaults filled in; throws ParameterError on unknown names,
/// non-integers where integers are required, or out-of-range values.
StructuralValues resolveStructural(const ModelDefinition& model, const std::map<std::string, double>& given);

// Registration functions, one per model file (explicit, so that static linking keeps them).
ModelDefinition resistorVoltageModel();
ModelDefinition resistorCurrentModel();
ModelDefinition pendulumCartesianModel();
ModelDefinition massSpringDamperModel();
ModelDefinition massChainModel();
ModelDefinition chainModel();
ModelDefinition fourbarModel();
ModelDefinition bouncingBallModel();
ModelDefinition flywheelBipedModel();  // models/FlywheelBiped.cpp
ModelDefinition pendulumVsReactionWheelModel(), batPercussionModel(), twoMassEquivalentModel(), appendixBMechanismModel();  // models/Equivalence.cpp
ModelDefinition capturePointModel(), rimlessWheelModel();  // models/CapturePoint.cpp, models/RimlessWheel.cpp
ModelDefinition pendulumOnBaseModel();  // models/PendulumOnBase.cpp

}  // namespace acausim::models
