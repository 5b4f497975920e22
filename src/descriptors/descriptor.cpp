#include "seqsim/descriptors/descriptor.hpp"

#include "seqsim/core/error.hpp"

namespace seqsim {

double Descriptor::distance(ConstVectorRef a, ConstVectorRef b) const {
  return metric_distance(metric_, a, b);
}

void Descriptor::distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b, double* out) const {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) out[i * b.size() + j] = distance(a[i], b[j]);
}

Eigen::VectorXd Descriptor::distance_bound_key(ConstVectorRef) const {
  throw std::logic_error(std::string(name()) + ": no distance bound");
}

double Descriptor::distance_lower_bound(ConstVectorRef, ConstVectorRef) const {
  throw std::logic_error(std::string(name()) + ": no distance bound");
}

std::string Descriptor::vector_key() const {
  std::string key(name());
  key += " metric=";
  key += metric_name(metric());
  // Asked once per frame and descriptor: the current values alone (parameters() would also
  // build the defaults and copy every field's documentation).
  const ParameterList current = parameter_list(false);
  for (const Parameter& field : current.fields()) key += " " + field.name() + "=" + field.text();
  return key;
}

Eigen::VectorXd frame_descriptor_vector(const FrameContext& frame, const Descriptor& descriptor) {
  const std::string key = descriptor.vector_key();
  if (key.empty()) return descriptor.compute(frame);
  struct Vector {
    Eigen::VectorXd values;
  };
  return frame.product<Vector>(key, [&] { return Vector{descriptor.compute(frame)}; }).values;
}

std::vector<ParameterValue> Descriptor::parameters() const {
  const ParameterList current = parameter_list(false), defaults = parameter_list(true);
  std::vector<ParameterValue> values;
  for (std::size_t k = 0; k < current.fields().size(); ++k) {
    const Parameter& field = current.fields()[k];
    values.push_back({field.name(), field.text(), defaults.fields().at(k).text(), field.doc(), field.kind(),
                      field.constraint()});
  }
  return values;
}

void Descriptor::set_parameter(const std::string& name, const std::string& value) {
  const ParameterList list = parameter_list(false);
  if (const Parameter* field = list.find(name)) return assign_parameter(*field, value);
  throw OptionError("descriptor " + std::string(this->name()) + " has no parameter '" + name + "' (it has: " +
                    list.names() + ")");
}

}  // namespace seqsim
