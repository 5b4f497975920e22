#pragma once
/// \file
/// The one interface through which the pipeline sees every descriptor.

#include <Eigen/Core>
#include <string>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <string_view>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/frame_context.hpp"
#include "seqsim/descriptors/parameters.hpp"
#include "seqsim/similarity/metrics.hpp"

namespace seqsim {

/// A parameter as text: its current and default value, kind and what values it takes.
struct ParameterValue {
  std::string name;
  std::string value;
  std::string default_value;
  std::string doc;
  ParameterKind kind = ParameterKind::integer;
  std::string constraint;  ///< e.g. "integer, [1, 1000]", "one of lbo|pca|wavelet"
};

/// The transformations of a whole run (every frame and the run's reference frame alike) that a
/// descriptor's method claims leave its distances unchanged. The conformance test checks every
/// claim of every registered descriptor.
struct Invariance {
  enum class Rotation { none, about_up_axis, any };
  Rotation rotation = Rotation::none;
  bool translation = false;
  bool scale = false;  ///< uniform scaling

  /// Rotation, translation and uniform scaling: a similarity transform.
  static Invariance similarity() { return {Rotation::any, true, true}; }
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
  /// What the method claims not to change under.
  virtual Invariance invariance() const = 0;

  /// The descriptor vector of one frame. Pure: same frame (and seed), same result, on any
  /// thread count. \throw NumericalError when the frame admits no meaningful value.
  virtual Eigen::VectorXd compute(const FrameContext& frame) const = 0;

  /// Makes the run-level products that compute() will ask for from the run's first frame
  /// (\p first is RunContext::first_frame(): a spectral encoding's dictionary), so that a run can
  /// make those of all its descriptors in parallel before it describes any frame. Optional: the
  /// products are the same either way, and an error here is ignored (compute() meets it again and
  /// reports it for the frame). Nothing unless overridden.
  virtual void prepare_run(const FrameContext& first) const { (void)first; }

  /// What compute() depends on besides the frame: the name, the metric and every parameter's
  /// value. Empty for a descriptor that holds more than its parameters (an attached dictionary);
  /// its vectors are then never shared (frame_descriptor_vector). Two descriptors with one
  /// non-empty key compute the same vector.
  virtual std::string vector_key() const;

  /// Distance between two descriptor vectors; the selected metric unless overridden
  /// (rotation-search descriptors compare up to rotation).
  virtual double distance(ConstVectorRef a, ConstVectorRef b) const;
  /// distance(a[i], b[j]) for every i, j into out[i * b.size() + j]: the same numbers, bit for
  /// bit. One call per pair unless overridden by a descriptor that measures many pairs faster
  /// together (the rotation-searched histograms, and fused through them). No vector is empty.
  virtual void distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b, double* out) const;

  /// Whether distance_lower_bound() exists for the current parameters and metric: an exact
  /// nearest-neighbour search (--neighbors) then evaluates distance() only for pairs whose bound
  /// does not already rule them out. False unless overridden.
  virtual bool has_distance_bound() const { return false; }
  /// A frame's key for distance_lower_bound(), from its vector. \pre has_distance_bound().
  virtual Eigen::VectorXd distance_bound_key(ConstVectorRef vector) const;
  /// A lower bound of distance(a, b) from the keys of a and b: never above it but for rounding
  /// (the search allows a relative 1e-9), and much cheaper. \pre has_distance_bound().
  virtual double distance_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b) const;

  /// A vector whose L2 distances rank pairs roughly as distance() does, cheap to compare: the
  /// approximate nearest-neighbour search (--neighbors-approximate) finds its candidates by it.
  /// The vector itself unless overridden (the rotation-searched histograms: their rings'
  /// azimuthal spectral magnitudes, which no rotation about the up axis changes).
  virtual Eigen::VectorXd neighbor_proxy(ConstVectorRef vector) const { return vector; }

  /// Whether distance() measures with the selected metric; false for a descriptor that combines
  /// its components' own distances (fused), to which --metric does not apply.
  virtual bool uses_metric() const { return true; }
  Metric metric() const { return metric_; }
  void set_metric(Metric metric) { metric_ = metric; }

  std::vector<ParameterValue> parameters() const;
  /// Sets one parameter from its text form; a rejected value leaves the descriptor as it was.
  /// \throw OptionError for an unknown name, a value that does not parse, is out of its declared
  /// range, or breaks a rule between fields; the message names the descriptor and the field.
  void set_parameter(const std::string& name, const std::string& value);

 protected:
  explicit Descriptor(Metric metric) : metric_(metric) {}
  /// The declared fields bound to a copy of the current parameters (\p defaults: of a
  /// default-constructed parameters struct), for reading.
  virtual ParameterList parameter_list(bool defaults) const = 0;
  /// Parses \p value into a copy of the parameters, checks the rules between fields, and keeps
  /// the copy. \throw OptionError.
  virtual void assign_parameter(const Parameter& field, const std::string& value) = 0;

 private:
  Metric metric_;
};

/// \p descriptor's vector of \p frame, computed once per frame for every descriptor of the same
/// vector_key() and kept with the frame: the fused descriptor's components cost nothing more when
/// the run computes the same descriptors itself. A descriptor with an empty key computes its own.
/// \throw what compute() throws (every descriptor of the key gets the same error).
Eigen::VectorXd frame_descriptor_vector(const FrameContext& frame, const Descriptor& descriptor);

/// Rules between the fields of a parameters struct, checked after every change (each field's
/// own range is declared with it). A parameters struct with such rules declares an overload
/// `void validate(const Params&)` beside its `describe(ParameterList&, Params&)`.
/// \throw OptionError saying which fields disagree (the caller adds the descriptor's name).
template <class Params>
void validate(const Params&) {}

/// Whether `describe(ParameterList&, Params&)` exists.
template <class Params, class = void>
struct has_describe : std::false_type {};
template <class Params>
struct has_describe<Params, std::void_t<decltype(describe(std::declval<ParameterList&>(), std::declval<Params&>()))>>
    : std::true_type {};

/// Implements the parameter plumbing for a descriptor whose parameters struct is Params, from
/// the free function `describe(ParameterList&, Params&)` (and `validate(const Params&)`).
/// A descriptor whose fields or rules depend on more than the struct (its variant) overrides
/// declare() and check(), and checks its parameters in its own constructor.
template <class Params>
class DescriptorWithParameters : public Descriptor {
 public:
  const Params& params() const { return params_; }

 protected:
  DescriptorWithParameters(Params params, Metric metric) : Descriptor(metric), params_(std::move(params)) {
    validate(params_);
  }
  /// Declares the fields of \p p (any Params, not necessarily this descriptor's). A Params with
  /// no describe() must override this.
  virtual void declare(ParameterList& list, Params& p) const {
    if constexpr (has_describe<Params>::value)
      describe(list, p);
    else
      throw std::logic_error(std::string(name()) + ": declare() is not overridden and its parameters have no describe()");
  }
  /// The rules between fields of \p p. \throw OptionError.
  virtual void check(const Params& p) const { validate(p); }

  ParameterList parameter_list(bool defaults) const override {
    auto copy = std::make_shared<Params>(defaults ? Params{} : params_);
    ParameterList list(copy);
    declare(list, *copy);
    return list;
  }
  void assign_parameter(const Parameter& field, const std::string& value) override {
    Params candidate = params_;
    ParameterList list;
    declare(list, candidate);
    list.find(field.name())->set(name(), value);
    try {
      check(candidate);
    } catch (const OptionError& e) {
      throw OptionError("parameter " + std::string(name()) + "." + field.name() + "=" + value + ": " + e.what());
    }
    params_ = std::move(candidate);
  }

  Params params_;
};

}  // namespace seqsim
