#include "seqsim/sequences/expression.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "seqsim/core/error.hpp"

namespace seqsim {

enum class expression_detail::Op : unsigned char {
  push,
  load,
  negate,
  add,
  subtract,
  multiply,
  divide,
  less,
  less_equal,
  greater,
  greater_equal,
  equal,
  not_equal,
  sin,
  cos,
  pow,
  max,
  min,
  floor,
  positive,
  select,
};

namespace {

using expression_detail::Instruction;
using expression_detail::Op;

struct FunctionEntry {
  const char* name;
  int arity;
  Op op;
  const char* doc;
};

// pow(x, 2) is x * x: compilers turn std::pow(x, 2.0) into one multiplication (GCC and Clang do
// at any optimisation level), so curves moved out of C++ keep their values bit for bit.
constexpr FunctionEntry functions[] = {
    {"sin", 1, Op::sin, "sin(x): sine, x in radians"},
    {"cos", 1, Op::cos, "cos(x): cosine, x in radians"},
    {"pow", 2, Op::pow, "pow(x, y): x to the power y (pow(x, 2) is x * x)"},
    {"max", 2, Op::max, "max(a, b): the larger (a when they compare equal, like std::max)"},
    {"min", 2, Op::min, "min(a, b): the smaller (a when they compare equal, like std::min)"},
    {"floor", 1, Op::floor, "floor(x): the largest integer not above x"},
    {"positive", 1, Op::positive, "positive(x): max(x, 0)"},
    {"select", 3, Op::select, "select(c, a, b): a where c is not 0, else b (both are evaluated)"},
};

/// Nesting deeper than this is rejected rather than risking the parser's stack.
constexpr int max_depth = 200;

bool is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c); }

}  // namespace

/// Recursive descent over the grammar in the header, emitting postfix instructions.
class ExpressionParser {
 public:
  ExpressionParser(std::string_view text, const Expression::Lookup& lookup, const SourceLocation& where)
      : text_(text), lookup_(lookup), where_(where) {}

  Expression run() {
    skip_space();
    if (at_end()) fail(position_, "expected an expression");
    comparison(0);
    if (!at_end()) fail(position_, "unexpected '" + std::string(token_text()) + "'");
    std::sort(out_.variables_.begin(), out_.variables_.end());
    out_.variables_.erase(std::unique(out_.variables_.begin(), out_.variables_.end()), out_.variables_.end());
    int depth = 0;
    for (const Instruction& instruction : out_.program_) {
      depth += stack_effect(instruction.op);
      out_.max_stack_ = std::max(out_.max_stack_, depth);
    }
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(std::size_t position, const std::string& what) const {
    throw InputError(where_.path, where_.line, what + " (column " + std::to_string(where_.column + position) + ")");
  }

  bool at_end() const { return position_ >= text_.size(); }
  char peek(std::size_t ahead = 0) const { return position_ + ahead < text_.size() ? text_[position_ + ahead] : '\0'; }
  void skip_space() {
    while (!at_end() && (peek() == ' ' || peek() == '\t')) ++position_;
  }
  /// The token at the current position, for messages.
  std::string_view token_text() const {
    std::size_t end = position_;
    if (is_name_char(peek()) || peek() == '.')
      while (end < text_.size() && (is_name_char(text_[end]) || text_[end] == '.')) ++end;
    else
      end = std::min(text_.size(), position_ + 1);
    return text_.substr(position_, end - position_);
  }
  bool accept(std::string_view symbol) {
    if (text_.substr(position_, symbol.size()) != symbol) return false;
    position_ += symbol.size();
    skip_space();
    return true;
  }
  void emit(Op op) { out_.program_.push_back({op, -1, 0.0}); }

  static int stack_effect(Op op) {
    switch (op) {
      case Op::push:
      case Op::load:
        return 1;
      case Op::negate:
      case Op::sin:
      case Op::cos:
      case Op::floor:
      case Op::positive:
        return 0;
      case Op::select:
        return -2;
      default:
        return -1;  // the binary operators and functions
    }
  }

  void comparison(int depth) {
    if (depth > max_depth) fail(position_, "expression nested too deeply");
    sum(depth);
    static constexpr std::pair<std::string_view, Op> comparisons[] = {{"<=", Op::less_equal}, {">=", Op::greater_equal},
                                                                      {"==", Op::equal},      {"!=", Op::not_equal},
                                                                      {"<", Op::less},        {">", Op::greater}};
    for (const auto& [symbol, op] : comparisons)
      if (accept(symbol)) {
        sum(depth);
        emit(op);
        for (const auto& [again, unused] : comparisons)
          if (text_.substr(position_, again.size()) == again)
            fail(position_, "comparisons do not chain: write select(a < b, select(b < c, 1, 0), 0)");
        return;
      }
  }

  void sum(int depth) {
    product(depth);
    for (;;) {
      const Op op = accept("+") ? Op::add : accept("-") ? Op::subtract : Op::push;
      if (op == Op::push) return;  // no operator follows
      product(depth);
      emit(op);
    }
  }

  void product(int depth) {
    unary(depth);
    for (;;) {
      const Op op = accept("*") ? Op::multiply : accept("/") ? Op::divide : Op::push;
      if (op == Op::push) return;  // no operator follows
      unary(depth);
      emit(op);
    }
  }

  void unary(int depth) {
    if (depth > max_depth) fail(position_, "expression nested too deeply");
    if (accept("-")) {
      unary(depth + 1);
      emit(Op::negate);
      return;
    }
    primary(depth);
  }

  void primary(int depth) {
    const std::size_t start = position_;
    if (at_end()) fail(position_, "expected a number, a name or '(' at the end");
    if (accept("(")) {
      comparison(depth + 1);
      if (!accept(")"))
        fail(position_, at_end() ? "missing ')'" : "expected ')', not '" + std::string(token_text()) + "'");
      return;
    }
    if (is_digit(peek()) || (peek() == '.' && is_digit(peek(1)))) return number();
    if (!is_name_start(peek())) fail(position_, "unexpected '" + std::string(token_text()) + "'");
    while (is_name_char(peek())) ++position_;
    const std::string name(text_.substr(start, position_ - start));
    skip_space();
    if (accept("(")) return call(name, start, depth);
    for (const FunctionEntry& function : functions)
      if (name == function.name) fail(start, "'" + name + "' is a function: write " + function.doc);
    std::string why;
    const int slot = lookup_(name, why);
    if (slot < 0) fail(start, "unknown variable '" + name + "'" + (why.empty() ? "" : ": " + why));
    out_.program_.push_back({Op::load, slot, 0.0});
    out_.variables_.push_back(slot);
  }

  void number() {
    const std::size_t start = position_;
    while (is_digit(peek())) ++position_;
    if (peek() == '.') {
      ++position_;
      while (is_digit(peek())) ++position_;
    }
    if ((peek() == 'e' || peek() == 'E') &&
        (is_digit(peek(1)) || ((peek(1) == '+' || peek(1) == '-') && is_digit(peek(2))))) {
      position_ += 2;
      while (is_digit(peek())) ++position_;
    }
    if (is_name_char(peek()) || peek() == '.') {
      while (is_name_char(peek()) || peek() == '.') ++position_;
      fail(start, "malformed number '" + std::string(text_.substr(start, position_ - start)) + "'");
    }
    double value = 0.0;
    const char* first = text_.data() + start;
    const char* last = text_.data() + position_;
    const auto [end, error] = std::from_chars(first, last, value);  // correctly rounded, like a literal
    if (error != std::errc() || end != last || !std::isfinite(value))
      fail(start, "number '" + std::string(first, last) + "' is out of range");
    out_.program_.push_back({Op::push, -1, value});
    skip_space();
  }

  void call(const std::string& name, std::size_t start, int depth) {
    const FunctionEntry* function = nullptr;
    for (const FunctionEntry& entry : functions)
      if (name == entry.name) function = &entry;
    if (!function) {
      std::string names;
      for (const FunctionEntry& entry : functions) names += (names.empty() ? "" : ", ") + std::string(entry.name);
      fail(start, "unknown function '" + name + "' (functions: " + names + ")");
    }
    int arguments = 0;
    if (!accept(")")) {
      do {
        comparison(depth + 1);
        ++arguments;
      } while (accept(","));
      if (!accept(")"))
        fail(position_, at_end() ? "missing ')'" : "expected ',' or ')', not '" + std::string(token_text()) + "'");
    }
    if (arguments != function->arity)
      fail(start, name + " takes " + std::to_string(function->arity) + " argument" + (function->arity == 1 ? "" : "s") +
                      ", not " + std::to_string(arguments) + ": " + function->doc);
    emit(function->op);
  }

  std::string_view text_;
  const Expression::Lookup& lookup_;
  const SourceLocation& where_;
  std::size_t position_ = 0;
  Expression out_;
};

Expression Expression::parse(std::string_view text, const Lookup& lookup, const SourceLocation& where) {
  return ExpressionParser(text, lookup, where).run();
}

namespace {

/// Runs the postfix program. Every operation is the one the same C++ expression performs
/// (std::max(a, b) is a < b ? b : a, and so on), in the order written.
double run_program(const std::vector<Instruction>& program, const double* values, double* stack) {
  int top = -1;  // index of the top of the stack
  for (const Instruction& instruction : program) {
    switch (instruction.op) {  // operations on at most the top operand
      case Op::push:
        stack[++top] = instruction.value;
        continue;
      case Op::load:
        stack[++top] = values[instruction.slot];
        continue;
      case Op::negate:
        stack[top] = -stack[top];
        continue;
      case Op::sin:
        stack[top] = std::sin(stack[top]);
        continue;
      case Op::cos:
        stack[top] = std::cos(stack[top]);
        continue;
      case Op::floor:
        stack[top] = std::floor(stack[top]);
        continue;
      case Op::positive:
        stack[top] = std::max(stack[top], 0.0);
        continue;
      case Op::select:
        stack[top - 2] = stack[top - 2] != 0.0 ? stack[top - 1] : stack[top];
        top -= 2;
        continue;
      default:
        break;
    }
    const double b = stack[top--];  // binary operations: a (below) op b (top)
    double& a = stack[top];
    switch (instruction.op) {
      case Op::add:
        a = a + b;
        break;
      case Op::subtract:
        a = a - b;
        break;
      case Op::multiply:
        a = a * b;
        break;
      case Op::divide:
        a = a / b;
        break;
      case Op::less:
        a = a < b ? 1.0 : 0.0;
        break;
      case Op::less_equal:
        a = a <= b ? 1.0 : 0.0;
        break;
      case Op::greater:
        a = a > b ? 1.0 : 0.0;
        break;
      case Op::greater_equal:
        a = a >= b ? 1.0 : 0.0;
        break;
      case Op::equal:
        a = a == b ? 1.0 : 0.0;
        break;
      case Op::not_equal:
        a = a != b ? 1.0 : 0.0;
        break;
      case Op::pow:
        a = b == 2.0 ? a * a : std::pow(a, b);
        break;
      case Op::max:
        a = std::max(a, b);
        break;
      case Op::min:
        a = std::min(a, b);
        break;
      default:
        break;  // handled above
    }
  }
  return stack[0];
}

}  // namespace

double Expression::evaluate(const double* values) const {
  constexpr int small = 32;
  if (max_stack_ <= small) {
    std::array<double, small> stack;
    return run_program(program_, values, stack.data());
  }
  std::vector<double> stack(static_cast<std::size_t>(max_stack_));
  return run_program(program_, values, stack.data());
}

std::vector<std::string> expression_functions() {
  std::vector<std::string> docs;
  for (const FunctionEntry& function : functions) docs.emplace_back(function.doc);
  return docs;
}

}  // namespace seqsim
