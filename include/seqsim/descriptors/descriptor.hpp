#pragma once
/// \file
/// The one interface through which the pipeline sees every descriptor.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "seqsim/descriptors/frame_context.hpp"
#include "seqsim/similarity/metrics.hpp"

namespace seqsim {

/// One field of a descriptor's parameters struct, exposed for --param and --list-descriptors.
struct ParameterField {
  std::string name;
  std::variant<int*, double*, std::string*> field;  ///< a string holds e.g. a file name
  std::string doc;  ///< meaning, and where the default comes from
};

/// A parameter as text: its current and default value.
struct ParameterValue {
  std::string name;
  std::string value;
  std::string default_value;
  std::string doc;
  bool is_text = false;  ///< a string field (written as a JSON string), else a number
};

/// A per-frame shape descriptor: a vector computed from a frame, and a distance between two.
class Descriptor {
 public:
  virtual ~Descriptor() = default;

  /// Stable name used on the command line and in output file names.
  virtual std::string_view name() const = 0;
  virtual std::string_view summary() const = 0;
  /// The paper the method and its defaults come from.
  virtual std::string_view citation() const = 0;
  virtual Metric default_metric() const = 0;

  /// The descriptor vector of one frame. Pure: same frame (and seed), same result, on any
  /// thread count. \throw NumericalError when the frame admits no meaningful value.
  virtual Eigen::VectorXd compute(const FrameContext& frame) const = 0;

  /// Distance between two descriptor vectors; the selected metric unless overridden
  /// (rotation-search descriptors compare up to rotation).
  virtual double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;

  Metric metric() const { return metric_; }
  void set_metric(Metric metric) { metric_ = metric; }

  std::vector<ParameterValue> parameters() const;
  /// \throw OptionError for an unknown name or a value that does not parse or is out of range.
  void set_parameter(const std::string& name, const std::string& value);

 protected:
  explicit Descriptor(Metric metric) : metric_(metric) {}
  /// The fields of this descriptor's parameters struct, as pointers into this object.
  virtual std::vector<ParameterField> parameter_fields() = 0;
  /// The same fields' values in a default-constructed parameters struct, as text.
  virtual std::vector<std::string> default_values() const = 0;
  /// Checks the parameters after a change. \throw OptionError.
  virtual void validate_parameters() const = 0;

 private:
  Metric metric_;
};

/// A field's current value as text.
std::string field_text(const ParameterField& field);

/// Implements the parameter plumbing for a descriptor whose parameters struct is Params;
/// the free functions `describe(Params&)` (its fields) and `validate(const Params&)` go with it.
template <class Params>
class DescriptorWithParameters : public Descriptor {
 public:
  const Params& params() const { return params_; }

 protected:
  DescriptorWithParameters(Params params, Metric metric) : Descriptor(metric), params_(params) {
    Params defaults;
    for (const ParameterField& field : describe(defaults)) default_values_.push_back(field_text(field));
  }
  std::vector<ParameterField> parameter_fields() override { return describe(params_); }
  std::vector<std::string> default_values() const override { return default_values_; }
  void validate_parameters() const override { validate(params_); }

  Params params_;

 private:
  std::vector<std::string> default_values_;
};

}  // namespace seqsim
