#include "acausim/engine/expr/Differentiation.h"

#include <stdexcept>

namespace acausim {

Expression Differentiator::operator()(const Expression& e) {
  if (const auto* found = memo_.find(e.get())) return found->second;
  const ExpressionNode& n = e.node();
  const auto& a = n.arguments;
  auto d = [&](std::size_t i) { return (*this)(a[i]); };
  Expression r;
  switch (n.operation) {
    case Operation::Constant: r = constant(0.0); break;
    case Operation::Symbol:
    case Operation::Variable:
    case Operation::Parameter:
    case Operation::Time: r = seed_(n); break;
    case Operation::Derivative:
      throw std::logic_error("Differentiator: der() must be flattened into a derivative variable first");
    // piecewise constant between events: zero derivative
    case Operation::Pre:
    case Operation::Sample:
    case Operation::Initial:
    case Operation::Discrete:
    case Operation::PreVariable:
    case Operation::PreDiscrete:
    case Operation::Mode:
    case Operation::SampleFlag: r = constant(0.0); break;
    case Operation::Add: r = d(0) + d(1); break;
    case Operation::Subtract: r = d(0) - d(1); break;
    case Operation::Multiply: r = d(0) * a[1] + a[0] * d(1); break;
    case Operation::Divide: {
      const Expression da = d(0), db = d(1);
      // (a/b)' = a'/b - a b'/b^2, written so that a constant denominator stays one division
      r = db.isConstant(0.0) ? da / a[1] : (da - e * db) / a[1];
      break;
    }
    case Operation::Negate: r = -d(0); break;
    case Operation::Power: {
      const Expression da = d(0), db = d(1);
      if (a[1].isConstant()) {
        const double k = a[1].constantValue();
        r = (k == 2.0 ? 2.0 * a[0] : k * pow(a[0], k - 1.0)) * da;
      } else {
        r = e * (db * log(a[0]) + a[1] * da / a[0]);
      }
      break;
    }
    case Operation::Sin: r = cos(a[0]) * d(0); break;
    case Operation::Cos: r = -(sin(a[0]) * d(0)); break;
    case Operation::Tan: r = (1.0 + e * e) * d(0); break;
    case Operation::Asin: r = d(0) / sqrt(1.0 - a[0] * a[0]); break;
    case Operation::Acos: r = -(d(0) / sqrt(1.0 - a[0] * a[0])); break;
    case Operation::Atan: r = d(0) / (1.0 + a[0] * a[0]); break;
    case Operation::Atan2: {
      const Expression dy = d(0), dx = d(1);
      r = (a[1] * dy - a[0] * dx) / (a[0] * a[0] + a[1] * a[1]);
      break;
    }
    case Operation::Exp: r = e * d(0); break;
    case Operation::Log: r = d(0) / a[0]; break;
    case Operation::Sqrt: r = d(0) / (2.0 * e); break;
    case Operation::Abs: r = sign(a[0]) * d(0); break;
    case Operation::Min: r = ifThenElse(noEvent(a[0] < a[1]), d(0), d(1)); break;
    case Operation::Max: r = ifThenElse(noEvent(a[0] > a[1]), d(0), d(1)); break;
    case Operation::IfThenElse: r = ifThenElse(a[0], d(1), d(2)); break;
    case Operation::NoEvent: r = noEvent(d(0)); break;
    case Operation::MultiplyAdd:
    case Operation::MultiplySubtract:
    case Operation::NegatedMultiplyAdd:
      throw std::logic_error("Differentiator: a fused tape operation in an expression (only tapes hold them)");
    case Operation::Sign:
    case Operation::Less:
    case Operation::LessEqual:
    case Operation::Greater:
    case Operation::GreaterEqual:
    case Operation::And:
    case Operation::Or:
    case Operation::Not: r = constant(0.0); break;
  }
  memo_.insert(e.get(), std::make_pair(e, r));
  return r;
}

Expression partialDerivative(const Expression& e, Operation kind, std::int64_t index) {
  Differentiator d([&](const ExpressionNode& leaf) {
    return constant(leaf.operation == kind && leaf.index == index ? 1.0 : 0.0);
  });
  return d(e);
}

namespace {
// d/dt of a leaf: der(v) for variables, 1 for time, 0 for what is constant between events.
Expression timeDerivativeOfLeaf(const ExpressionNode& leaf, const std::function<Expression(std::int64_t)>& derivativeOfVariable) {
  switch (leaf.operation) {
    case Operation::Variable: return derivativeOfVariable(leaf.index);
    case Operation::Time: return constant(1.0);
    case Operation::Parameter:
    case Operation::Discrete:
    case Operation::PreVariable:
    case Operation::PreDiscrete:
    case Operation::Mode:
    case Operation::SampleFlag:
    case Operation::Initial: return constant(0.0);
    default: throw std::logic_error("timeDerivative: unexpected leaf (symbols must be flattened first)");
  }
}
}  // namespace

TimeDerivative::TimeDerivative(std::function<Expression(std::int64_t)> derivativeOfVariable)
    : derivativeOfVariable_(std::move(derivativeOfVariable)),
      differentiator_([this](const ExpressionNode& leaf) { return timeDerivativeOfLeaf(leaf, derivativeOfVariable_); }) {}

Expression TimeDerivative::operator()(const Expression& e) {
  differentiator_.clear();
  return differentiator_(e);
}

Expression timeDerivative(const Expression& e, const std::function<Expression(std::int64_t)>& derivativeOfVariable) {
  Differentiator d([&](const ExpressionNode& leaf) { return timeDerivativeOfLeaf(leaf, derivativeOfVariable); });
  return d(e);
}

}  // namespace acausim
