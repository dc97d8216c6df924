#include "acausim/engine/expr/Expression.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "acausim/engine/expr/FlatHashMap.h"
#include "acausim/engine/expr/ScalarOperation.h"

namespace acausim {

namespace {

struct OperationInfo {
  const char* name;
  int arity;
};

constexpr OperationInfo info(Operation operation) {
  switch (operation) {
    case Operation::Constant: return {"constant", 0};
    case Operation::Symbol: return {"symbol", 0};
    case Operation::Variable: return {"variable", 0};
    case Operation::Parameter: return {"parameter", 0};
    case Operation::Time: return {"time", 0};
    case Operation::Derivative: return {"der", 1};
    case Operation::Add: return {"+", 2};
    case Operation::Subtract: return {"-", 2};
    case Operation::Multiply: return {"*", 2};
    case Operation::Divide: return {"/", 2};
    case Operation::Negate: return {"-", 1};
    case Operation::Power: return {"^", 2};
    case Operation::Sin: return {"sin", 1};
    case Operation::Cos: return {"cos", 1};
    case Operation::Tan: return {"tan", 1};
    case Operation::Asin: return {"asin", 1};
    case Operation::Acos: return {"acos", 1};
    case Operation::Atan: return {"atan", 1};
    case Operation::Atan2: return {"atan2", 2};
    case Operation::Exp: return {"exp", 1};
    case Operation::Log: return {"log", 1};
    case Operation::Sqrt: return {"sqrt", 1};
    case Operation::Abs: return {"abs", 1};
    case Operation::Sign: return {"sign", 1};
    case Operation::Min: return {"min", 2};
    case Operation::Max: return {"max", 2};
    case Operation::IfThenElse: return {"if", 3};
    case Operation::Less: return {"<", 2};
    case Operation::LessEqual: return {"<=", 2};
    case Operation::Greater: return {">", 2};
    case Operation::GreaterEqual: return {">=", 2};
    case Operation::And: return {"and", 2};
    case Operation::Or: return {"or", 2};
    case Operation::Not: return {"not", 1};
    case Operation::NoEvent: return {"noEvent", 1};
    case Operation::Pre: return {"pre", 1};
    case Operation::Sample: return {"sample", 2};
    case Operation::Initial: return {"initial", 0};
    case Operation::Discrete: return {"discrete", 0};
    case Operation::PreVariable: return {"preVariable", 0};
    case Operation::PreDiscrete: return {"preDiscrete", 0};
    case Operation::Mode: return {"mode", 0};
    case Operation::SampleFlag: return {"sampleFlag", 0};
    case Operation::MultiplyAdd: return {"fma", 3};
    case Operation::MultiplySubtract: return {"fms", 3};
    case Operation::NegatedMultiplyAdd: return {"fnma", 3};
  }
  return {"?", 0};
}

const NodePointer& zeroNode() {
  static const NodePointer zero = std::make_shared<const ExpressionNode>(ExpressionNode{Operation::Constant, 0.0, -1, {}, 0});
  return zero;
}

// A node built in place by make_shared: the arguments are moved once, into the node (an
// aggregate would be built as a temporary and moved again; parenthesized aggregate
// initialization would avoid that, but the fuzzers' clang does not have it).
struct NodeInPlace : ExpressionNode {
  NodeInPlace(Operation op, double v, std::int64_t i, ExpressionArguments&& a, std::size_t d) {
    operation = op;
    value = v;
    index = i;
    arguments = std::move(a);
    depth = d;
  }
};

NodePointer newNode(Operation operation, double value, std::int64_t index, ExpressionArguments&& arguments) {
  std::size_t depth = 0;
  for (const auto& a : arguments) depth = std::max(depth, a.node().depth + 1);
  return std::make_shared<const NodeInPlace>(operation, value, index, std::move(arguments), depth);
}
NodePointer newLeaf(Operation operation, double value, std::int64_t index) {
  return std::make_shared<const NodeInPlace>(operation, value, index, ExpressionArguments{}, 0);
}

// Algebraic identities applied at construction. They keep symbolic derivatives small
// (most partial derivatives of mechanics equations are 0, 1 or a single factor).
// (An optional rather than an out-parameter: a default Expression is the shared zero node,
// whose reference count every makeNode call would otherwise touch.)
std::optional<Expression> simplify(Operation op, const ExpressionArguments& a) {
  auto is = [&](std::size_t i, double v) { return a[i].isConstant(v); };
  switch (op) {
    case Operation::Add:
      if (is(0, 0)) return a[1];
      if (is(1, 0)) return a[0];
      if (a[1].operation() == Operation::Negate) return a[0] - a[1].argument(0);
      break;
    case Operation::Subtract:
      if (is(1, 0)) return a[0];
      if (is(0, 0)) return -a[1];
      if (a[0].sameNodeAs(a[1])) return constant(0.0);
      if (a[1].operation() == Operation::Negate) return a[0] + a[1].argument(0);
      break;
    case Operation::Multiply:
      if (is(0, 0) || is(1, 0)) return constant(0.0);
      if (is(0, 1)) return a[1];
      if (is(1, 1)) return a[0];
      if (is(0, -1)) return -a[1];
      if (is(1, -1)) return -a[0];
      break;
    case Operation::Divide:
      if (is(0, 0)) return constant(0.0);
      if (is(1, 1)) return a[0];
      if (is(1, -1)) return -a[0];
      break;
    case Operation::Negate:
      if (a[0].operation() == Operation::Negate) return a[0].argument(0);
      break;
    case Operation::Power:
      if (is(1, 1)) return a[0];
      if (is(1, 0)) return constant(1.0);
      break;
    case Operation::IfThenElse:
      if (a[1].sameNodeAs(a[2])) return a[1];
      // equal constant branches (the derivative of a switched law in a variable that
      // appears in neither branch: if c then 0 else 0)
      if (a[1].isConstant() && a[2].isConstant() && a[1].constantValue() == a[2].constantValue()) return a[1];
      break;
    case Operation::NoEvent:
      if (a[0].isConstant() || a[0].operation() == Operation::NoEvent) return a[0];
      break;
    default: break;
  }
  return std::nullopt;
}

}  // namespace

const char* operationName(Operation operation) { return info(operation).name; }
namespace {
// A table built at compile time: the tape specializer and builder and the factory ask for
// every node (a function-local static would test its guard at each call).
constexpr std::array<std::int8_t, 256> arityTable = [] {
  std::array<std::int8_t, 256> t{};
  for (int k = 0; k < 256; ++k) t[k] = static_cast<std::int8_t>(info(static_cast<Operation>(k)).arity);
  return t;
}();
}  // namespace
int operationArity(Operation operation) { return arityTable[static_cast<std::uint8_t>(operation)]; }
bool isRelation(Operation operation) {
  return operation == Operation::Less || operation == Operation::LessEqual || operation == Operation::Greater ||
         operation == Operation::GreaterEqual;
}

Expression::Expression() : node_(zeroNode()) {}
namespace {
// The constants the factory and the differentiators make most often, one shared node each
// (compared by their bits, so -0.0 stays a node of its own).
NodePointer constantNode(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  if (bits == 0) return zeroNode();  // the most frequent, before any other static is touched
  struct Common {
    NodePointer one, minusOne, two, half;
  };
  static const Common common{newLeaf(Operation::Constant, 1.0, -1), newLeaf(Operation::Constant, -1.0, -1),
                             newLeaf(Operation::Constant, 2.0, -1), newLeaf(Operation::Constant, 0.5, -1)};
  if (value == 1.0) return common.one;
  if (value == -1.0) return common.minusOne;
  if (value == 2.0) return common.two;
  if (value == 0.5) return common.half;
  return newLeaf(Operation::Constant, value, -1);
}
}  // namespace

Expression::Expression(double value) : node_(constantNode(value)) {}
Expression::Expression(int value) : Expression(static_cast<double>(value)) {}


Expression constant(double value) { return Expression(value); }
Expression time() { return makeLeaf(Operation::Time, -1); }

Expression makeLeaf(Operation operation, std::int64_t index) {
  if (operationArity(operation) != 0 || operation == Operation::Constant)
    throw std::logic_error(std::string("makeLeaf: not a named leaf: ") + operationName(operation));
  return Expression(newLeaf(operation, 0.0, index));
}

void ExpressionArguments::tooMany() { throw std::logic_error("ExpressionArguments: more than three arguments"); }

void ExpressionArguments::outOfRange(std::size_t i, std::size_t count) {
  throw std::out_of_range("expression argument " + std::to_string(i) + " of " + std::to_string(count));
}

Expression makeNode(Operation operation, const std::vector<Expression>& arguments) {
  if (arguments.size() > ExpressionArguments::capacity)
    throw std::logic_error(std::string("makeNode: wrong argument count for ") + operationName(operation));
  ExpressionArguments list;
  for (const Expression& a : arguments) list.push(a);
  return makeNode(operation, std::move(list));
}

Expression makeNode(Operation operation, ExpressionArguments arguments) {
  const int arity = operationArity(operation);
  if (arity == 0 || static_cast<int>(arguments.size()) != arity)
    throw std::logic_error(std::string("makeNode: wrong argument count for ") + operationName(operation));
  bool allConstant = operation != Operation::Derivative && operation != Operation::Pre && operation != Operation::Sample;
  for (const auto& a : arguments) allConstant = allConstant && a.isConstant();
  if (allConstant) {
    double x[3] = {0, 0, 0};
    for (std::size_t i = 0; i < arguments.size(); ++i) x[i] = arguments[i].constantValue();
    return constant(applyOperation(operation, x[0], x[1], x[2]));
  }
  if (operation == Operation::Derivative && arguments[0].isConstant()) return constant(0.0);
  if (std::optional<Expression> simplified = simplify(operation, arguments)) return std::move(*simplified);
  return Expression(newNode(operation, 0.0, -1, std::move(arguments)));
}

Expression operator+(const Expression& a, const Expression& b) { return makeNode(Operation::Add, ExpressionArguments(a, b)); }
Expression operator-(const Expression& a, const Expression& b) { return makeNode(Operation::Subtract, ExpressionArguments(a, b)); }
Expression operator*(const Expression& a, const Expression& b) { return makeNode(Operation::Multiply, ExpressionArguments(a, b)); }
Expression operator/(const Expression& a, const Expression& b) { return makeNode(Operation::Divide, ExpressionArguments(a, b)); }
Expression operator-(const Expression& a) { return makeNode(Operation::Negate, ExpressionArguments(a)); }
Expression& operator+=(Expression& a, const Expression& b) { return a = a + b; }
Expression& operator-=(Expression& a, const Expression& b) { return a = a - b; }
Expression& operator*=(Expression& a, const Expression& b) { return a = a * b; }

Expression pow(const Expression& base, const Expression& exponent) { return makeNode(Operation::Power, ExpressionArguments(base, exponent)); }
Expression sin(const Expression& x) { return makeNode(Operation::Sin, ExpressionArguments(x)); }
Expression cos(const Expression& x) { return makeNode(Operation::Cos, ExpressionArguments(x)); }
Expression tan(const Expression& x) { return makeNode(Operation::Tan, ExpressionArguments(x)); }
Expression asin(const Expression& x) { return makeNode(Operation::Asin, ExpressionArguments(x)); }
Expression acos(const Expression& x) { return makeNode(Operation::Acos, ExpressionArguments(x)); }
Expression atan(const Expression& x) { return makeNode(Operation::Atan, ExpressionArguments(x)); }
Expression atan2(const Expression& y, const Expression& x) { return makeNode(Operation::Atan2, ExpressionArguments(y, x)); }
Expression exp(const Expression& x) { return makeNode(Operation::Exp, ExpressionArguments(x)); }
Expression log(const Expression& x) { return makeNode(Operation::Log, ExpressionArguments(x)); }
Expression sqrt(const Expression& x) { return makeNode(Operation::Sqrt, ExpressionArguments(x)); }
Expression abs(const Expression& x) { return makeNode(Operation::Abs, ExpressionArguments(x)); }
Expression sign(const Expression& x) { return makeNode(Operation::Sign, ExpressionArguments(x)); }
Expression min(const Expression& a, const Expression& b) { return makeNode(Operation::Min, ExpressionArguments(a, b)); }
Expression max(const Expression& a, const Expression& b) { return makeNode(Operation::Max, ExpressionArguments(a, b)); }
Expression square(const Expression& x) { return x * x; }

Expression operator<(const Expression& a, const Expression& b) { return makeNode(Operation::Less, ExpressionArguments(a, b)); }
Expression operator<=(const Expression& a, const Expression& b) { return makeNode(Operation::LessEqual, ExpressionArguments(a, b)); }
Expression operator>(const Expression& a, const Expression& b) { return makeNode(Operation::Greater, ExpressionArguments(a, b)); }
Expression operator>=(const Expression& a, const Expression& b) { return makeNode(Operation::GreaterEqual, ExpressionArguments(a, b)); }
Expression operator&&(const Expression& a, const Expression& b) { return makeNode(Operation::And, ExpressionArguments(a, b)); }
Expression operator||(const Expression& a, const Expression& b) { return makeNode(Operation::Or, ExpressionArguments(a, b)); }
Expression operator!(const Expression& a) { return makeNode(Operation::Not, ExpressionArguments(a)); }
Expression ifThenElse(const Expression& condition, const Expression& a, const Expression& b) {
  return makeNode(Operation::IfThenElse, ExpressionArguments(condition, a, b));
}
Expression noEvent(const Expression& x) { return makeNode(Operation::NoEvent, ExpressionArguments(x)); }
Expression der(const Expression& x) { return makeNode(Operation::Derivative, ExpressionArguments(x)); }
Expression pre(const Expression& variable) { return makeNode(Operation::Pre, ExpressionArguments(variable)); }
Expression sample(const Expression& start, const Expression& interval) { return makeNode(Operation::Sample, ExpressionArguments(start, interval)); }
Expression initial() { return makeLeaf(Operation::Initial, -1); }
Expression logistic(const Expression& x, const Expression& offset, const Expression& decay) {
  // Overflow-free: for z < 0 use e^z / (1 + e^z). Both branches are the same function, so
  // the branch choice needs no event; neither branch nor its derivative overflows to
  // inf/inf for large |z|, as the plain form's derivative does once |z| > ~709.
  const Expression z = decay * (x - offset);
  return ifThenElse(noEvent(z >= 0.0), 1.0 / (1.0 + exp(-z)), exp(z) / (1.0 + exp(z)));
}
Expression smoothStep(const Expression& x, const Expression& width) {
  const Expression s = noEvent(min(max(x / width, 0.0), 1.0));
  return s * s * (3.0 - 2.0 * s);
}

Equation operator==(const Expression& lhs, const Expression& rhs) { return Equation{lhs, rhs}; }

namespace {

int precedence(Operation op) {
  switch (op) {
    case Operation::Or: return 1;
    case Operation::And: return 2;
    case Operation::Less:
    case Operation::LessEqual:
    case Operation::Greater:
    case Operation::GreaterEqual: return 3;
    case Operation::Add:
    case Operation::Subtract: return 4;
    case Operation::Multiply:
    case Operation::Divide: return 5;
    case Operation::Negate: return 6;
    case Operation::Power: return 7;
    default: return 10;
  }
}

// Appends to a string rather than an ostream: descriptions are printed for every equation,
// and a stream per call cost more than the printing.
void print(std::string& out, const Expression& e, const LeafNamer& namer, int budget) {
  const ExpressionNode& n = e.node();
  if (budget <= 0) {
    out += "...";
    return;
  }
  switch (n.operation) {
    case Operation::Constant: {
      // as an ostream with precision 12 writes it, without building a stream per constant
      char text[32];
      if (n.value == std::trunc(n.value) && std::fabs(n.value) < 1e12) {
        // an integer below 10^12 is printed by "%.12g" as its digits (no exponent, no
        // point; "-0" for -0.0), which to_chars writes for a fraction of snprintf's cost
        if (n.value == 0.0) {
          out += std::signbit(n.value) ? "-0" : "0";
        } else {
          const auto end = std::to_chars(text, text + sizeof text, static_cast<long long>(n.value)).ptr;
          out.append(text, end);
        }
        return;
      }
      std::snprintf(text, sizeof text, "%.12g", n.value);
      out += text;
      return;
    }
    case Operation::Time: out += "time"; return;
    case Operation::Initial: out += "initial()"; return;
    case Operation::Symbol:
    case Operation::Variable:
    case Operation::Parameter:
    case Operation::Discrete:
    case Operation::Mode:
    case Operation::SampleFlag: out += namer(n); return;
    case Operation::PreVariable:
    case Operation::PreDiscrete: {
      ExpressionNode base = n;
      base.operation = n.operation == Operation::PreVariable ? Operation::Variable : Operation::Discrete;
      out += "pre(";
      out += namer(base);
      out += ')';
      return;
    }
    default: break;
  }
  const int p = precedence(n.operation);
  auto child = [&](std::size_t i, bool rightAssociative) {
    const Expression& c = n.arguments[i];
    const int pc = precedence(c.operation());
    const bool parens = pc < p || (rightAssociative && pc == p && pc < 10);
    if (parens) out += '(';
    print(out, c, namer, budget - 1);
    if (parens) out += ')';
  };
  switch (n.operation) {
    case Operation::Add:
    case Operation::Subtract:
    case Operation::Multiply:
    case Operation::Divide:
    case Operation::Power:
    case Operation::Less:
    case Operation::LessEqual:
    case Operation::Greater:
    case Operation::GreaterEqual:
    case Operation::And:
    case Operation::Or:
      child(0, false);
      out += ' ';
      out += operationName(n.operation);
      out += ' ';
      child(1, n.operation != Operation::Add && n.operation != Operation::Multiply);
      return;
    case Operation::Negate:
      out += '-';
      child(0, true);
      return;
    case Operation::IfThenElse:
      out += "(if ";
      print(out, n.arguments[0], namer, budget - 1);
      out += " then ";
      print(out, n.arguments[1], namer, budget - 1);
      out += " else ";
      print(out, n.arguments[2], namer, budget - 1);
      out += ')';
      return;
    default:
      out += operationName(n.operation);
      out += '(';
      for (std::size_t i = 0; i < n.arguments.size(); ++i) {
        if (i) out += ", ";
        print(out, n.arguments[i], namer, budget - 1);
      }
      out += ')';
  }
}

}  // namespace

std::string toString(const Expression& e, const LeafNamer& namer) {
  std::string out;
  out.reserve(64);  // most texts (hierarchical names) outgrow the short-string buffer at once
  print(out, e, namer, 24);
  return out;
}

std::size_t countNodes(const Expression& e) {
  FlatHashMap<const ExpressionNode*, char, AddressHash> seen;
  std::vector<const ExpressionNode*> stack{e.get()};
  while (!stack.empty()) {
    const ExpressionNode* n = stack.back();
    stack.pop_back();
    if (!seen.insert(n, 1).second) continue;
    for (const auto& a : n->arguments) stack.push_back(a.get());
  }
  return seen.size();
}

}  // namespace acausim
