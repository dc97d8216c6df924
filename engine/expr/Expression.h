#pragma once
// Immutable, reference-counted expression graph (the CasADi "SX" idea: small op codes,
// shared sub-graphs, constant folding in the factory). Nodes never change after creation,
// so one graph can be read by many threads and shared by many compiled models.
//
// Two leaf vocabularies live in the same node type:
//  * before flattening, a component's declarations are `Symbol` leaves carrying a globally
//    unique id (see model/Component.h);
//  * after flattening, `Variable` and `Parameter` leaves carry an index into the flat tables.
// `Derivative` only exists before flattening: flattening turns der(v) into its own variable.

#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace acausim {

enum class Operation : std::uint8_t {
  // leaves
  Constant,
  Symbol,     // index = symbol id (pre-flatten)
  Variable,   // index = flat variable index
  Parameter,  // index = flat parameter index
  Time,
  // time derivative of the single argument (pre-flatten only)
  Derivative,
  // arithmetic
  Add,
  Subtract,
  Multiply,
  Divide,
  Negate,
  Power,
  // elementary functions
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Atan2,
  Exp,
  Log,
  Sqrt,
  Abs,
  Sign,
  Min,
  Max,
  // logic: relations and connectives yield 1.0 or 0.0
  IfThenElse,
  Less,
  LessEqual,
  Greater,
  GreaterEqual,
  And,
  Or,
  Not,
  // marks a sub-expression whose relations must not generate events
  NoEvent,
  // ---- hybrid (events) ----
  Pre,          // pre(v): value of v just before the current event (pre-flatten: 1 argument)
  Sample,       // sample(start, interval): true at start + k*interval (pre-flatten: 2 arguments)
  Initial,      // initial(): true during the initialization event only (leaf)
  Discrete,     // leaf: index = flat discrete-variable index (changes only at events)
  PreVariable,  // leaf: pre() of flat variable `index`
  PreDiscrete,  // leaf: pre() of flat discrete variable `index`
  Mode,         // leaf: value (0/1) of event-generating relation `index`, frozen between events
  SampleFlag,   // leaf: 1 during the event instant of sample clock `index`, else 0
  // ---- fused, tape-only (engine/compile/TapeSpecialization.h makes them; expressions
  // never contain them): a * b + c, a * b - c, c - a * b, each rounded as the two
  // operations it replaces ----
  MultiplyAdd,
  MultiplySubtract,
  NegatedMultiplyAdd,
};

/// Printable name of an operation ("sin", "+", ...).
const char* operationName(Operation operation);
/// Number of arguments an operation takes.
int operationArity(Operation operation);
/// True for Less, LessEqual, Greater, GreaterEqual.
bool isRelation(Operation operation);

class Expression;
struct ExpressionNode;
using NodePointer = std::shared_ptr<const ExpressionNode>;

/// A handle to an immutable expression node. Copying is cheap (a reference count).
class Expression {
 public:
  Expression();  // the constant 0
  Expression(double value);  // NOLINT: implicit on purpose, so that 2*x reads naturally
  Expression(int value);     // NOLINT
  explicit Expression(NodePointer node) : node_(std::move(node)) {}

  // The accessors are inline (defined after ExpressionNode below): every graph walk of the
  // compiler calls them per node, and out of line they were a tenth of its instructions.
  const ExpressionNode& node() const { return *node_; }
  const ExpressionNode* get() const { return node_.get(); }
  Operation operation() const;
  bool isConstant() const;
  bool isConstant(double value) const;  // exactly this constant
  double constantValue() const;         // only for constants
  std::int64_t index() const;           // for Symbol / Variable / Parameter leaves
  std::size_t argumentCount() const;
  const Expression& argument(std::size_t i) const;  // throws std::out_of_range
  /// Same node (pointer identity): the graph is built with sharing, so this is the cheap test.
  bool sameNodeAs(const Expression& other) const { return node_ == other.node_; }

 private:
  NodePointer node_;
};

/// The at most three arguments of a node, stored in the node itself: a node is one
/// allocation, not two (the compiler creates millions of them for a large model, and
/// allocation was a third of its time with a heap vector per node).
class ExpressionArguments {
 public:
  static constexpr std::size_t capacity = 3;
  ExpressionArguments() = default;
  explicit ExpressionArguments(const Expression& a) { push(a); }
  ExpressionArguments(const Expression& a, const Expression& b) {
    push(a);
    push(b);
  }
  ExpressionArguments(const Expression& a, const Expression& b, const Expression& c) {
    push(a);
    push(b);
    push(c);
  }
  ExpressionArguments(const ExpressionArguments& other) {
    for (const Expression& e : other) push(e);
  }
  ExpressionArguments(ExpressionArguments&& other) noexcept {
    for (Expression& e : other.items()) push(std::move(e));
  }
  ExpressionArguments& operator=(const ExpressionArguments& other) {
    if (this != &other) {
      clear();
      for (const Expression& e : other) push(e);
    }
    return *this;
  }
  ExpressionArguments& operator=(ExpressionArguments&& other) noexcept {
    if (this != &other) {
      clear();
      for (Expression& e : other.items()) push(std::move(e));
    }
    return *this;
  }
  ~ExpressionArguments() { clear(); }

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const Expression& operator[](std::size_t i) const { return begin()[i]; }
  const Expression& at(std::size_t i) const;  // throws std::out_of_range
  const Expression* begin() const { return std::launder(reinterpret_cast<const Expression*>(storage_)); }
  const Expression* end() const { return begin() + count_; }
  /// Appends an argument (at most `capacity`).
  void push(Expression e) {
    if (count_ == capacity) tooMany();
    new (storage_ + count_ * sizeof(Expression)) Expression(std::move(e));
    ++count_;
  }

 private:
  struct Range {
    Expression* first;
    Expression* last;
    Expression* begin() const { return first; }
    Expression* end() const { return last; }
  };
  Range items() {
    Expression* first = std::launder(reinterpret_cast<Expression*>(storage_));
    return {first, first + count_};
  }
  void clear() {
    for (Expression& e : items()) e.~Expression();
    count_ = 0;
  }
  [[noreturn]] static void tooMany();
 public:
  [[noreturn]] static void outOfRange(std::size_t i, std::size_t count);

 private:
  alignas(Expression) unsigned char storage_[capacity * sizeof(Expression)];
  std::uint8_t count_ = 0;
};

struct ExpressionNode {
  Operation operation = Operation::Constant;
  double value = 0.0;           // Constant
  std::int64_t index = -1;      // Symbol id, Variable index or Parameter index
  ExpressionArguments arguments;
  std::size_t depth = 0;        // longest path to a leaf; bounds recursion in printing
};

inline Operation Expression::operation() const { return node_->operation; }
inline bool Expression::isConstant() const { return node_->operation == Operation::Constant; }
inline bool Expression::isConstant(double value) const { return isConstant() && node_->value == value; }
inline double Expression::constantValue() const { return node_->value; }
inline std::int64_t Expression::index() const { return node_->index; }
inline std::size_t Expression::argumentCount() const { return node_->arguments.size(); }
inline const Expression& Expression::argument(std::size_t i) const {
  if (i >= node_->arguments.size()) ExpressionArguments::outOfRange(i, node_->arguments.size());
  return node_->arguments[i];
}
inline const Expression& ExpressionArguments::at(std::size_t i) const {
  if (i >= count_) outOfRange(i, count_);
  return begin()[i];
}

// ---- factory: every node is created here, with constant folding and identities ----
Expression makeNode(Operation operation, ExpressionArguments arguments);
Expression makeNode(Operation operation, const std::vector<Expression>& arguments);
Expression makeLeaf(Operation operation, std::int64_t index);
Expression constant(double value);
Expression time();  // the independent variable t

// ---- arithmetic ----
Expression operator+(const Expression& a, const Expression& b);
Expression operator-(const Expression& a, const Expression& b);
Expression operator*(const Expression& a, const Expression& b);
Expression operator/(const Expression& a, const Expression& b);
Expression operator-(const Expression& a);
Expression& operator+=(Expression& a, const Expression& b);
Expression& operator-=(Expression& a, const Expression& b);
Expression& operator*=(Expression& a, const Expression& b);

Expression pow(const Expression& base, const Expression& exponent);
Expression sin(const Expression& x);
Expression cos(const Expression& x);
Expression tan(const Expression& x);
Expression asin(const Expression& x);
Expression acos(const Expression& x);
Expression atan(const Expression& x);
Expression atan2(const Expression& y, const Expression& x);
Expression exp(const Expression& x);
Expression log(const Expression& x);
Expression sqrt(const Expression& x);
Expression abs(const Expression& x);
Expression sign(const Expression& x);
Expression min(const Expression& a, const Expression& b);
Expression max(const Expression& a, const Expression& b);
Expression square(const Expression& x);

// ---- logic ----
Expression operator<(const Expression& a, const Expression& b);
Expression operator<=(const Expression& a, const Expression& b);
Expression operator>(const Expression& a, const Expression& b);
Expression operator>=(const Expression& a, const Expression& b);
Expression operator&&(const Expression& a, const Expression& b);
Expression operator||(const Expression& a, const Expression& b);
Expression operator!(const Expression& a);
/// if condition (non-zero) then a else b
Expression ifThenElse(const Expression& condition, const Expression& a, const Expression& b);
/// Relations inside are evaluated directly and never create events.
Expression noEvent(const Expression& x);

/// Time derivative of any expression; `der(x)` on a variable is the usual case.
Expression der(const Expression& x);

/// The value of a variable (continuous or discrete) just before the current event.
Expression pre(const Expression& variable);
/// A clock for when-conditions: true at the instants start + k*interval, k = 0, 1, ...
Expression sample(const Expression& start, const Expression& interval);
/// True during the initialization of a simulation only (for `when initial()`).
Expression initial();
/// 1/(1 + e^(-decay (x - offset))): the thesis's smooth switch (appendix D.2), event-free.
Expression logistic(const Expression& x, const Expression& offset, const Expression& decay);
/// C1-smooth step from 0 (x <= 0) to 1 (x >= width): 3s^2 - 2s^3 with s = x/width, event-free.
Expression smoothStep(const Expression& x, const Expression& width);

/// An equation lhs = rhs, written in models as `lhs == rhs`.
struct Equation {
  Expression lhs;
  Expression rhs;
  /// The residual lhs - rhs, whose zero the solver seeks.
  Expression residual() const { return lhs - rhs; }
};
Equation operator==(const Expression& lhs, const Expression& rhs);

/// Names the leaves when printing: receives the leaf node, returns its name.
using LeafNamer = std::function<std::string(const ExpressionNode&)>;
/// Infix text of an expression, for messages and `describe`. Deep graphs are abbreviated.
std::string toString(const Expression& e, const LeafNamer& namer);

/// Number of distinct nodes in the graph (shared nodes counted once).
std::size_t countNodes(const Expression& e);

}  // namespace acausim
