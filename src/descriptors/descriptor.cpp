#include "seqsim/descriptors/descriptor.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "seqsim/core/error.hpp"

namespace seqsim {

std::string field_text(const ParameterField& field) {
  std::ostringstream out;
  std::visit([&out](auto* value) { out << *value; }, field.field);
  return out.str();
}

double Descriptor::distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  return metric_distance(metric_, a, b);
}

std::vector<ParameterValue> Descriptor::parameters() const {
  // parameter_fields() hands out writable pointers; reading through them does not change *this.
  auto fields = const_cast<Descriptor*>(this)->parameter_fields();
  const auto defaults = default_values();
  std::vector<ParameterValue> values;
  for (std::size_t k = 0; k < fields.size(); ++k)
    values.push_back({fields[k].name, field_text(fields[k]), defaults.at(k), fields[k].doc,
                      std::holds_alternative<std::string*>(fields[k].field)});
  return values;
}

void Descriptor::set_parameter(const std::string& name, const std::string& value) {
  for (ParameterField& field : parameter_fields()) {
    if (field.name != name) continue;
    const std::string where = std::string(this->name()) + "." + name;
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          T parsed{};
          if constexpr (std::is_same_v<T, std::string>) {
            parsed = value;
          } else {
            const char* end = value.data() + value.size();
            const auto [ptr, ec] = std::from_chars(value.data(), end, parsed);
            if (value.empty() || ec != std::errc() || ptr != end)
              throw OptionError("parameter " + where + ": cannot read '" + value + "' as a number");
            if constexpr (std::is_floating_point_v<T>) {
              // inf, nan and subnormal values parse but make no sense as a size, range or weight,
              // and a subnormal range overflows every bin computation that divides by it.
              if (!std::isfinite(parsed) || (parsed != 0 && !std::isnormal(parsed)))
                throw OptionError("parameter " + where + ": '" + value +
                                  "' is not a finite number of normal magnitude");
            }
          }
          const T previous = *target;
          *target = parsed;
          try {
            validate_parameters();
          } catch (...) {
            *target = previous;  // a rejected value leaves the descriptor as it was
            throw;
          }
        },
        field.field);
    return;
  }
  std::string known;
  for (const ParameterField& field : parameter_fields()) known += (known.empty() ? "" : ", ") + field.name;
  throw OptionError("descriptor " + std::string(this->name()) + " has no parameter '" + name + "' (it has: " +
                    known + ")");
}

}  // namespace seqsim
