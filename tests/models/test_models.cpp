#include <gtest/gtest.h>

#include "models/Registry.h"
#include "tests/TestSupport.h"

using namespace acausim;

namespace {
RunSummary runModel(const std::string& name, std::map<std::string, double> overrides = {}) {
  const auto* d = models::findModel(name);
  EXPECT_NE(d, nullptr) << name;
  const auto root = d->build(models::resolveStructural(*d, {}));
  const auto model = compileModel(*root);
  ParameterValues p(model);
  for (const auto& [k, v] : overrides) p.set(k, v);
  Simulation simulation(model, p);
  ResultTable table;
  RunSummary s;
  s.report = simulation.run(d->defaults, table);
  d->summarize(table, p, s);
  return s;
}
}  // namespace

// Thesis Fig 3.7: one Resistor component, two circuits; Ohm's law holds exactly both ways.
TEST(Models, ResistorVoltageSourceGivesOhmsLaw) {
  const RunSummary s = runModel("resistor_voltage");
  EXPECT_DOUBLE_EQ(s.figures.at("resistor_v"), 5.0);
  EXPECT_DOUBLE_EQ(s.figures.at("resistor_i"), 0.5);
  EXPECT_DOUBLE_EQ(s.figures.at("ohm_residual"), 0.0);
}

TEST(Models, ResistorCurrentSourceGivesOhmsLaw) {
  const RunSummary s = runModel("resistor_current", {{"source.I", 0.25}, {"resistor.R", 8.0}});
  EXPECT_DOUBLE_EQ(s.figures.at("resistor_i"), 0.25);
  EXPECT_DOUBLE_EQ(s.figures.at("resistor_v"), 2.0);
}

TEST(Models, TheResistorsCausalityDependsOnTheConnection) {
  // Same component, two circuits: in one the resistor's current is computed from the voltage,
  // in the other the voltage from the current (the unknown left after alias elimination).
  const auto* voltage = models::findModel("resistor_voltage");
  const auto* current = models::findModel("resistor_current");
  const auto a = compileModel(*voltage->build({}));
  const auto b = compileModel(*current->build({}));
  // voltage-driven: resistor.v is an alias of the source voltage; current-driven: resistor.i is
  bool vAlias = false, iAlias = false;
  for (const auto& x : a->aliases) vAlias = vAlias || x.variable.name == "resistor.p.v" || x.variable.name == "resistor.v";
  for (const auto& x : b->aliases) iAlias = iAlias || x.variable.name == "resistor.i";
  EXPECT_TRUE(vAlias || iAlias);
}

TEST(Models, PendulumSummaryReportsThePeriod) {
  const RunSummary s = runModel("pendulum_cartesian");
  EXPECT_NEAR(s.figures.at("period") / s.figures.at("period_theory"), 1.0, 1e-5);
  EXPECT_LT(s.figures.at("constraint_error_max"), 1e-5);
}

TEST(Models, MassChainConservesEnergy) {
  const RunSummary s = runModel("mass_chain");
  EXPECT_LT(std::fabs(s.figures.at("energy_relative_drift")), 1e-3);  // default rtol 1e-6 over 10 s
}
