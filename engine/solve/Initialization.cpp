#include "acausim/engine/solve/Initialization.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <Eigen/SparseQR>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "acausim/engine/expr/Transform.h"
#include "acausim/engine/model/ModelError.h"

namespace acausim {

std::vector<double> startValues(const CompiledModel& model, const std::vector<double>& parameters) {
  std::vector<double> values(model.variableCount(), 0.0);
  for (int v = 0; v < model.variableCount(); ++v) {
    const FlatVariable& var = model.system().variables[v];
    if (!var.hasStart) continue;
    values[v] = evaluate(var.start, [&](const ExpressionNode& leaf) {
      return leaf.operation == Operation::Parameter ? parameters[leaf.index] : 0.0;
    });
    if (!std::isfinite(values[v]))
      throw InitializationError("the start value of '" + var.name + "' is not a finite number");
  }
  return values;
}

std::vector<double> variableScales(const CompiledModel& model, const std::vector<double>& start) {
  std::vector<double> scale(model.variableCount(), 1.0);
  for (int v = 0; v < model.variableCount(); ++v) {
    const FlatVariable& var = model.system().variables[v];
    const double size = var.hasNominal ? std::fabs(var.nominal) : std::fabs(start[v]);
    if (var.hasNominal || size > 0) scale[v] = std::max(size, 1e-12);
  }
  return scale;
}

InitializationResult initializeConsistently(const CompiledModel& model, const std::vector<double>& parameters,
                                            double startTime, const InitializationOptions& options, const InitializationPoint& point) {
  const int n = model.variableCount();
  const int m = static_cast<int>(model.system().equations.size());
  const std::vector<double> start = point.values ? *point.values : startValues(model, parameters);
  std::vector<int> fixed;
  if (point.hold) {
    fixed = *point.hold;
  } else {
    for (int v = 0; v < n; ++v)
      if (model.system().variables[v].fixed) fixed.push_back(v);
  }
  const int rows = m + static_cast<int>(fixed.size());

  std::vector<double> residualWork, jacobianWork;
  model.residualTape().initializeWork(residualWork);
  model.jacobianTape().initializeWork(jacobianWork);
  if (point.discreteState) {
    model.loadDiscreteState(residualWork, *point.discreteState);
    model.loadDiscreteState(jacobianWork, *point.discreteState);
  }
  auto setInputs = [&](std::vector<double>& w, const std::vector<double>& x) { model.loadInputs(w, x, parameters, startTime); };
  std::vector<double> x = start;
  // Column scales from the model's own start values (also at events, so that the scaling
  // does not drift with the state), row scales from the Jacobian (below).
  const std::vector<double> scale = variableScales(model, point.values ? startValues(model, parameters) : start);
  std::vector<double> rowScale(rows, 0.0);
  for (std::size_t k = 0; k < fixed.size(); ++k) rowScale[m + k] = 1.0;  // (x - start) / scale is scaled already

  auto residuals = [&](const std::vector<double>& at, std::vector<double>& r) {
    setInputs(residualWork, at);
    model.residualTape().evaluate(residualWork.data());
    r.resize(rows);
    model.residualTape().gatherOutputs(residualWork.data(), r.data());
    for (std::size_t k = 0; k < fixed.size(); ++k) r[m + k] = (at[fixed[k]] - start[fixed[k]]) / scale[fixed[k]];
  };
  // The merit function: the largest scaled residual (infinite if any is not a number).
  auto norm = [&](const std::vector<double>& r) {
    double s = 0;
    for (int k = 0; k < rows; ++k) {
      const double v = r[k] / (rowScale[k] > 0 ? rowScale[k] : 1.0);
      s = std::isfinite(v) ? std::max(s, std::fabs(v)) : INFINITY;
    }
    return s;
  };
  std::vector<double> jacobianValues(model.jacobian().size());
  auto evaluateJacobian = [&](const std::vector<double>& at) {
    setInputs(jacobianWork, at);
    model.jacobianTape().evaluate(jacobianWork.data());
    model.jacobianTape().gatherOutputs(jacobianWork.data(), jacobianValues.data());
    // Row equilibration: the size of each equation's largest term, |dF/dv| times the
    // larger of the unknown's scale and its value at the iterate (so that rounding in the
    // terms stays near 1e-16 relative: a flywheel angle of 7e4 rad that started at 0, scale
    // 1, leaves a residual of 1e-11 rad that is rounding); kept from iteration to iteration
    // as the largest seen, so the merit function changes little.
    for (std::size_t k = 0; k < model.jacobian().size(); ++k) {
      const int v = model.jacobian()[k].variable;
      const double size = std::isfinite(at[v]) ? std::max(scale[v], std::fabs(at[v])) : scale[v];
      const double term = std::fabs(jacobianValues[k]) * size;
      if (std::isfinite(term)) rowScale[model.jacobian()[k].equation] = std::max(rowScale[model.jacobian()[k].equation], term);
    }
  };

  std::vector<double> r;
  evaluateJacobian(x);
  residuals(x, r);
  double rNorm = norm(r);
  InitializationResult result;
  const double roundingFloor = 1e-12;  // accepted when Gauss-Newton stalls there
  bool stalled = false;
  int iteration = 0;
  // Once the residuals meet the tolerance, one more Newton step is taken (and kept if it
  // does not make them worse than rounding): the residuals are scaled by the unknowns'
  // scales, and an unknown whose scale is far above its value (a multiplier of 5e-6 with no
  // start value, scale 1) is then known only to the tolerance times its scale; the step,
  // quadratically convergent, makes it accurate relative to its own size.
  bool polishing = false, polished = false;  // the last step / it was taken
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  struct {
    std::vector<int> outerIndex, innerIndex;
  } analysedPattern;  // the pattern `lu` was analysed for
  for (; iteration < options.maxIterations; ++iteration) {
    if (iteration > 0) {
      evaluateJacobian(x);
      rNorm = norm(r);  // the row scales may have grown
    }
    if (!(rNorm > options.tolerance)) polishing = true;
    // The scaled problem: A = R^-1 J S (rows by their size, columns by the unknowns'),
    // b = -R^-1 r, step s in units of the scales.
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(jacobianValues.size() + fixed.size() + n);
    for (std::size_t k = 0; k < model.jacobian().size(); ++k) {
      const double value = jacobianValues[k];
      const int e = model.jacobian()[k].equation, v = model.jacobian()[k].variable;
      if (value != 0.0 && std::isfinite(value)) triplets.emplace_back(e, v, value * scale[v] / (rowScale[e] > 0 ? rowScale[e] : 1.0));
    }
    for (std::size_t k = 0; k < fixed.size(); ++k) triplets.emplace_back(m + static_cast<int>(k), fixed[k], 1.0);
    Eigen::VectorXd rhs(rows);
    for (int k = 0; k < rows; ++k) rhs[k] = -(std::isfinite(r[k]) ? r[k] : 0.0) / (rowScale[k] > 0 ? rowScale[k] : 1.0);
    Eigen::VectorXd step;
    bool solved = false;
    if (rows == n) {
      // As many conditions as unknowns (the usual case, and always at events): Newton with a
      // sparse LU of A itself.
      Eigen::SparseMatrix<double> A(rows, n);
      A.setFromTriplets(triplets.begin(), triplets.end());
      A.makeCompressed();
      // The ordering (COLAMD) and elimination tree depend on the pattern only, which the
      // iterations usually share: analysed again only when an entry appeared or vanished (a
      // value became zero or not finite), so every factorization is the one a fresh analysis
      // gives.
      const bool samePattern = analysedPattern.outerIndex.size() == static_cast<std::size_t>(A.cols()) + 1 &&
                               std::equal(A.outerIndexPtr(), A.outerIndexPtr() + A.cols() + 1, analysedPattern.outerIndex.begin()) &&
                               analysedPattern.innerIndex.size() == static_cast<std::size_t>(A.nonZeros()) &&
                               std::equal(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros(), analysedPattern.innerIndex.begin());
      if (!samePattern) {
        lu.analyzePattern(A);
        analysedPattern.outerIndex.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.cols() + 1);
        analysedPattern.innerIndex.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
      }
      lu.factorize(A);
      if (lu.info() == Eigen::Success) {
        step = lu.solve(rhs);
        solved = lu.info() == Eigen::Success && step.allFinite();
      }
    }
    if (!solved) {
      // Over- or under-determined, or singular: Levenberg-Marquardt through a QR of
      // [A; mu I]. mu is far below the scaled problem's unit size, so determined directions
      // converge as with Gauss-Newton, while directions no condition fixes get no step.
      const double mu = 1e-9;
      for (int v = 0; v < n; ++v) triplets.emplace_back(rows + v, v, mu);
      Eigen::SparseMatrix<double> stacked(rows + n, n);
      stacked.setFromTriplets(triplets.begin(), triplets.end());
      stacked.makeCompressed();
      Eigen::VectorXd stackedRhs = Eigen::VectorXd::Zero(rows + n);
      stackedRhs.head(rows) = rhs;
      Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> qr;
      qr.compute(stacked);
      if (qr.info() != Eigen::Success) break;
      step = qr.solve(stackedRhs);
      if (qr.info() != Eigen::Success || !step.allFinite()) break;
    }
    // Backtracking line search on the merit function.
    double lambda = 1.0;
    std::vector<double> trial(n), trialResidual;
    bool improved = false;
    for (int backtrack = 0; backtrack < 30; ++backtrack, lambda *= 0.5) {
      for (int v = 0; v < n; ++v) trial[v] = x[v] + lambda * step[v] * scale[v];
      residuals(trial, trialResidual);
      const double trialNorm = norm(trialResidual);
      if (trialNorm < rNorm || (polishing && trialNorm <= std::max(rNorm, roundingFloor))) {
        improved = true;
        x = trial;
        r = trialResidual;
        rNorm = trialNorm;
        break;
      }
    }
    if (polishing) {
      polished = true;
      ++iteration;
      break;
    }
    if (!improved) {
      stalled = true;
      break;
    }
  }
  // Rounding limits how far the scaled residual can fall (about 1e-16 of the largest term);
  // a tolerance below that is met as well as it can be.
  const bool converged =
      rNorm <= options.tolerance || (rNorm <= roundingFloor && (stalled || polished || iteration == options.maxIterations));
  result.iterations = iteration;
  result.maxResidual = rNorm;
  if (!converged) {
    std::vector<int> order(rows);
    for (int k = 0; k < rows; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      auto size = [&](int k) { return std::isfinite(r[k]) ? std::fabs(r[k]) / (rowScale[k] > 0 ? rowScale[k] : 1.0) : INFINITY; };
      return size(a) > size(b);
    });
    std::ostringstream s;
    s.precision(6);
    s << (point.hold ? "re-initialization at an event failed at t = " + std::to_string(startTime) + ": no consistent point found after "
                     : std::string("initialization failed: no consistent initial point found after "))
      << iteration
      << " Gauss-Newton iterations (largest residual " << rNorm << " relative to the size of its equation's terms)."
      << " Conditions that could not be met:";
    for (int k = 0; k < std::min(rows, 5); ++k) {
      const int c = order[k];
      if (std::fabs(r[c]) <= options.tolerance * (rowScale[c] > 0 ? rowScale[c] : 1.0)) break;
      if (c < m) {
        const FlatEquation& e = model.system().equations[c];
        s << "\n  equation in '" << (e.component.empty() ? "(model)" : e.component) << "': " << e.description
          << "  (residual " << r[c] << ")";
        for (auto v : collectLeaves(e.residual, Operation::Variable))
          s << "\n      " << model.system().variables[v].name << " = " << x[v];
      } else {
        const int v = fixed[c - m];
        s << "\n  fixed start " << model.system().variables[v].name << " = " << start[v] << " (reached " << x[v] << ")";
      }
    }
    if (!fixed.empty()) {
      s << "\nFixed start values imposed:";
      for (int v : fixed) s << " " << model.system().variables[v].name << "=" << start[v];
    } else {
      s << "\nNo start value was fixed; all start values were guesses.";
    }
    s << "\nCheck that the fixed start values agree with the model's constraints, or fix fewer of them.";
    throw InitializationError(s.str());
  }
  result.values = x;
  return result;
}

}  // namespace acausim
