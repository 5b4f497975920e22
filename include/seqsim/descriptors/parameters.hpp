#pragma once
/// \file
/// Typed, declared parameters: a descriptor's parameters struct declares each field once, with
/// its kind (integer, real, boolean, named choice, text, list), its range or choices and its
/// meaning. Parsing, range checks and their messages, `-p NAME.field=VALUE`, --list-descriptors
/// and run.json all come from that one declaration.
///
///     void describe(ParameterList& list, D2Parameters& p) {
///       list.integer("samples", p.samples, Range::at_least(1), "random point pairs (...)");
///       list.choice("feature", p.feature, feature_choices, "the function mapped (...)");
///     }
///
/// Lists (a template list, a set of files) are written with commas, the one list separator
/// everywhere: `-p template-combined-lbo.template=sphere,a.obj`.

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace seqsim {

/// The interval a number parameter must lie in; optionally 0 as well ("0 = off").
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  bool or_zero = false;  ///< 0 is allowed besides the interval

  static Range any() { return {}; }
  static Range between(double lo, double hi) { return {lo, hi}; }
  static Range at_least(double lo) { return {lo}; }
  /// (0, hi], or (0, inf) without \p hi.
  static Range positive(double hi = std::numeric_limits<double>::infinity()) { return {0.0, hi, true, false}; }
  Range with_zero() const {
    Range r = *this;
    r.or_zero = true;
    return r;
  }

  bool contains(double value) const;
  /// "[1, 1000]", "(0, 16]", "at least 1", "0 or at least 4".
  std::string text() const;
};

enum class ParameterKind { integer, real, boolean, choice, text, list };

/// One declared field, bound to the parameters struct it was declared on.
class Parameter {
 public:
  const std::string& name() const { return name_; }
  ParameterKind kind() const { return kind_; }
  const std::string& doc() const { return doc_; }
  /// The named values of a choice ("lbo", "pca", "wavelet"); empty for other kinds.
  const std::vector<std::string>& choices() const { return choices_; }
  /// What a value must be: "integer in [1, 1000]", "one of lbo|pca|wavelet", "true|false", ...
  std::string constraint() const;

  /// The current value as text (the form set() reads back).
  std::string text() const { return get_(); }
  /// Parses \p value and stores it. \throw OptionError naming \p owner (the descriptor) and
  /// the field, saying what the value must be.
  void set(std::string_view owner, const std::string& value) const;

 private:
  friend class ParameterList;
  std::string name_;
  ParameterKind kind_ = ParameterKind::integer;
  std::string doc_;
  Range range_;
  std::vector<std::string> choices_;
  std::function<std::string()> get_;
  /// Returns an empty string on success, else what is wrong with the value.
  std::function<std::string(const std::string&)> set_;
};

/// The declared fields of one parameters struct, in declaration order.
class ParameterList {
 public:
  ParameterList() = default;
  /// A list whose fields point into \p owner (kept alive as long as the list).
  explicit ParameterList(std::shared_ptr<const void> owner) : owner_(std::move(owner)) {}

  void integer(std::string name, int& field, Range range, std::string doc);
  /// A real must also be finite and of normal magnitude (or 0): a subnormal range or size
  /// overflows every division by it.
  void real(std::string name, double& field, Range range, std::string doc);
  /// Reads true|false (also 1|0, yes|no, on|off); writes true|false.
  void boolean(std::string name, bool& field, std::string doc);
  void text(std::string name, std::string& field, std::string doc);
  /// Comma-separated items; empty items are refused.
  void list(std::string name, std::vector<std::string>& field, std::string doc);
  /// One of the named values of an enum field.
  template <class Enum>
  void choice(std::string name, Enum& field, std::vector<std::pair<std::string, Enum>> values, std::string doc) {
    std::vector<std::string> names;
    for (const auto& [value_name, value] : values) names.push_back(value_name);
    Parameter& p = add(std::move(name), ParameterKind::choice, std::move(doc));
    p.choices_ = std::move(names);
    p.get_ = [&field, values] {
      for (const auto& [value_name, value] : values)
        if (value == field) return value_name;
      return std::string("?");
    };
    p.set_ = [&field, values](const std::string& text) {
      for (const auto& [value_name, value] : values)
        if (value_name == text) {
          field = value;
          return std::string();
        }
      return std::string("not a choice");
    };
  }

  const std::vector<Parameter>& fields() const { return fields_; }
  /// \return nullptr when there is no field \p name.
  const Parameter* find(std::string_view name) const;
  /// "samples, bins, range".
  std::string names() const;

 private:
  Parameter& add(std::string name, ParameterKind kind, std::string doc);
  std::shared_ptr<const void> owner_;
  std::vector<Parameter> fields_;
};

/// Items of a comma-separated list; empty items are kept (so that callers can refuse them).
std::vector<std::string> split_commas(const std::string& text);
/// The items joined with commas.
std::string join_commas(const std::vector<std::string>& items);

/// The items of a repeatable comma-list option, in order (`--template a,b --template c` ->
/// a, b, c). \throw OptionError naming \p option for an empty item or no item at all.
std::vector<std::string> option_list_items(const std::string& option, const std::vector<std::string>& values);

/// Splits a `-p` value into its assignments: a comma separates two assignments only where the
/// text after it starts a new `NAME.field=`; any other comma belongs to the value (a list).
/// "d2.bins=32,t.template=sphere,a.obj,d1.bins=8" -> {"d2.bins=32", "t.template=sphere,a.obj", "d1.bins=8"}.
std::vector<std::string> split_assignments(const std::string& text);

}  // namespace seqsim
