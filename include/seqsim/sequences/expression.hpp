#pragma once
/// \file
/// A small, strict arithmetic expression language for the sequence definition files
/// (sequences/motions/*.motion, sequences/bodies/*.body): numbers, named variables, + - * /,
/// unary minus, parentheses, comparisons and a few functions, evaluated in double precision.
///
/// Evaluation does exactly what the same expression written in C++ does: binary operators are
/// left-associative and applied in the order written, every function is the <cmath> one (see
/// expression_functions()), and nothing is reassociated or folded differently. So a curve moved
/// from C++ into a file, written the same way, gives bit-identical values.

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace seqsim {

namespace expression_detail {
enum class Op : unsigned char;  ///< defined in expression.cpp
/// One step of the postfix program.
struct Instruction {
  Op op;
  int slot = -1;       ///< variable slot, for a load
  double value = 0.0;  ///< the constant, for a push
};
}  // namespace expression_detail

/// Where an expression's text starts, for messages: file, 1-based line and column.
struct SourceLocation {
  std::string path;
  std::size_t line = 0;
  std::size_t column = 1;
};

/// A parsed expression over numbered variables: evaluate() reads variable k from values[k].
/// Copyable; evaluate() is const and thread-safe.
class Expression {
 public:
  /// The slot of a variable name, or -1 when no variable of that name exists here; it may set
  /// \p why to a reason added to the message ("phase needs cycles = N on an earlier line").
  using Lookup = std::function<int(std::string_view name, std::string& why)>;

  /// Parses \p text. Grammar, loosest binding first:
  ///   comparison: sum [(< | <= | > | >= | == | !=) sum]   (1 when true, 0 when false; not chained)
  ///   sum:        product {(+ | -) product}
  ///   product:    unary {(* | /) unary}
  ///   unary:      - unary | primary
  ///   primary:    number | name | name ( comparison {, comparison} ) | ( comparison )
  /// Numbers are decimal (8, 0.5, 1e-3), read correctly rounded like a C++ literal.
  /// \p where is only for the messages.
  /// \throw InputError(where.path, where.line, ...) for bad syntax, an unknown variable or
  ///        function, or a wrong number of arguments, naming the column.
  static Expression parse(std::string_view text, const Lookup& lookup, const SourceLocation& where);

  /// The value, with variable slot k holding \p values[k] (every slot this expression reads,
  /// see variables(), must be within the array).
  double evaluate(const double* values) const;

  /// The slots this expression reads, ascending, each once.
  const std::vector<int>& variables() const { return variables_; }

 private:
  std::vector<expression_detail::Instruction> program_;  ///< postfix: operands before their operator
  std::vector<int> variables_;
  int max_stack_ = 0;
  friend class ExpressionParser;
};

/// The functions an expression may call, with their arity, as "name(args)" lines for docs and
/// messages: sin(x), cos(x), pow(x, y), max(a, b), min(a, b), floor(x), positive(x) (max(x, 0)),
/// select(c, a, b) (a where c is not 0, else b; both are evaluated).
std::vector<std::string> expression_functions();

}  // namespace seqsim
