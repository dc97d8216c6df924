#include "models/Registry.h"

#include <cmath>

#include "engine/model/ModelError.h"

namespace acausim::models {

const std::vector<ModelDefinition>& registry() {
  static const std::vector<ModelDefinition> models = {
      resistorVoltageModel(), resistorCurrentModel(), pendulumCartesianModel(), massSpringDamperModel(), massChainModel(), chainModel(), fourbarModel(), bouncingBallModel(), flywheelBipedModel(),
      pendulumVsReactionWheelModel(), batPercussionModel(), twoMassEquivalentModel(), appendixBMechanismModel(),
      capturePointModel(), rimlessWheelModel(),
      pendulumOnBaseModel(),
  };
  return models;
}

const ModelDefinition* findModel(const std::string& name) {
  for (const auto& m : registry())
    if (m.name == name) return &m;
  return nullptr;
}

StructuralValues resolveStructural(const ModelDefinition& model, const std::map<std::string, double>& given) {
  StructuralValues values;
  for (const auto& p : model.structuralParameters) values[p.name] = p.defaultValue;
  for (const auto& [name, value] : given) {
    const StructuralParameter* spec = nullptr;
    for (const auto& p : model.structuralParameters)
      if (p.name == name) spec = &p;
    if (!spec) throw ParameterError("model '" + model.name + "' has no structural parameter '" + name + "'");
    if (spec->integer && value != std::floor(value))
      throw ParameterError("structural parameter '" + name + "' of model '" + model.name + "' must be a whole number");
    if (!(value >= spec->min && value <= spec->max))
      throw ParameterError("structural parameter '" + name + "' of model '" + model.name + "' must lie in [" +
                           std::to_string(spec->min) + ", " + std::to_string(spec->max) + "]");
    values[name] = value;
  }
  return values;
}

}  // namespace acausim::models
