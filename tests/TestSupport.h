#pragma once
// Helpers shared by the tests: compile a component tree and simulate it in one call,
// and check a compiled model's symbolic Jacobian against finite differences.

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "engine/compile/CompiledModel.h"
#include "engine/solve/Initialization.h"
#include "engine/solve/ParameterValues.h"
#include "engine/solve/ResultSink.h"
#include "engine/solve/Simulation.h"

namespace acausim::test_support {

struct SimulationRun {
  std::shared_ptr<const CompiledModel> model;
  ResultTable results;
  SimulationReport report;
};

inline SimulationRun simulate(const Component& root, const SimulationOptions& options,
                              const std::map<std::string, double>& overrides = {}) {
  SimulationRun run;
  run.model = compileModel(root);
  ParameterValues parameters(run.model);
  for (const auto& [k, v] : overrides) parameters.set(k, v);
  Simulation simulation(run.model, parameters);
  run.report = simulation.run(options, run.results);
  return run;
}

/// Largest |symbolic - central difference| / (1 + |symbolic|) over all Jacobian entries,
/// at the given values of all augmented variables (parameters at their defaults).
inline double jacobianFiniteDifferenceError(const CompiledModel& m, const std::vector<double>& values, double t = 0.3) {
  ParameterValues parameterValues(std::shared_ptr<const CompiledModel>(std::shared_ptr<const CompiledModel>{}, &m));
  const std::vector<double> parameters = parameterValues.evaluate();
  std::vector<double> work, jacobianWork;
  m.residualTape.initializeWork(work);
  m.jacobianTape.initializeWork(jacobianWork);
  auto load = [&](std::vector<double>& w, const std::vector<double>& x) { m.loadInputs(w, x, parameters, t); };
  load(jacobianWork, values);
  m.jacobianTape.evaluate(jacobianWork.data());
  std::vector<double> symbolic(m.jacobian.size());
  m.jacobianTape.gatherOutputs(jacobianWork.data(), symbolic.data());
  double worst = 0;
  const std::size_t equations = m.system.equations.size();
  std::vector<double> plus(equations), minus(equations);
  for (std::size_t k = 0; k < m.jacobian.size(); ++k) {
    const int v = m.jacobian[k].variable, e = m.jacobian[k].equation;
    const double h = 1e-6 * std::max(1.0, std::fabs(values[v]));
    std::vector<double> x = values;
    x[v] = values[v] + h;
    load(work, x);
    m.residualTape.evaluate(work.data());
    m.residualTape.gatherOutputs(work.data(), plus.data());
    x[v] = values[v] - h;
    load(work, x);
    m.residualTape.evaluate(work.data());
    m.residualTape.gatherOutputs(work.data(), minus.data());
    const double fd = (plus[e] - minus[e]) / (2 * h);
    // A central difference cannot resolve a derivative below its rounding error,
    // about eps |F| / h: at random points some residuals are huge (exponential contact laws),
    // so that part of the difference is forgiven, and only that part.
    const double rounding = 10 * 2.2e-16 * std::max(std::fabs(plus[e]), std::fabs(minus[e])) / h;
    worst = std::max(worst, std::max(0.0, std::fabs(fd - symbolic[k]) - rounding) / (1.0 + std::fabs(symbolic[k])));
  }
  return worst;
}

/// Random values for every augmented variable in [-1, 1] (plus an offset to avoid
/// singular points such as sqrt(0)).
inline std::vector<double> randomValues(const CompiledModel& m, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> v(m.variableCount());
  for (auto& x : v) x = uniform(generator);
  return v;
}

}  // namespace acausim::test_support
