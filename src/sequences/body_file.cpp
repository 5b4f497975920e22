#include "seqsim/sequences/body_file.hpp"

#include <cmath>
#include <sstream>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/expression.hpp"
#include "sequences/definition_lines.hpp"

namespace seqsim {
namespace {

constexpr double pi = 3.14159265358979323846;

struct Field {
  const char* name;
  double BodyProportions::*member;
};
constexpr Field fields[] = {
    {"leg_length", &BodyProportions::leg_length},
    {"arm_length", &BodyProportions::arm_length},
    {"trunk_length", &BodyProportions::trunk_length},
    {"trunk_width", &BodyProportions::trunk_width},
    {"trunk_thickness", &BodyProportions::trunk_thickness},
    {"limb_thickness", &BodyProportions::limb_thickness},
    {"shoulder_width", &BodyProportions::shoulder_width},
    {"head_size", &BodyProportions::head_size},
    {"belly", &BodyProportions::belly},
};
constexpr std::size_t field_count = std::size(fields);

}  // namespace

std::vector<std::string> body_field_names() {
  std::vector<std::string> names;
  for (const Field& field : fields) names.emplace_back(field.name);
  return names;
}

BodyDefinition parse_body_file(const SequenceFile& file) {
  using definition_files::Line;
  BodyDefinition body;
  body.name = file.name;
  // Slot 0 is pi, slot 1 + k is field k (readable once set).
  double values[1 + field_count] = {pi};
  std::size_t set_on[field_count] = {};
  std::size_t description_line = 0;
  const auto fail = [&](const Line& line, const std::string& what) { definition_files::fail(file.path, line, what); };
  const Expression::Lookup lookup = [&](std::string_view name, std::string& why) -> int {
    if (name == "pi") return 0;
    for (std::size_t k = 0; k < field_count; ++k)
      if (name == fields[k].name) {
        if (set_on[k]) return static_cast<int>(1 + k);
        why = "a field can use only the fields set above it";
      }
    return -1;
  };

  for (const Line& line : definition_files::meaningful_lines(file.text)) {
    const std::string word = definition_files::leading_name(line);
    if (word == "description") {
      definition_files::read_description(file.path, line, body.description, description_line);
      continue;
    }
    std::size_t k = 0;
    while (k < field_count && word != fields[k].name) ++k;
    if (k == field_count) {
      std::string names;
      for (const Field& field : fields) names += (names.empty() ? "" : ", ") + std::string(field.name);
      fail(line, (word.empty() ? std::string("expected 'FIELD = VALUE' or 'description TEXT'")
                               : "unknown field '" + word + "'") +
                     " (fields: " + names + ")");
    }
    if (set_on[k]) fail(line, word + " is set twice (first on line " + std::to_string(set_on[k]) + ")");
    const Line rest = definition_files::rest_after(line, word.size());
    if (rest.text.empty() || rest.text.front() != '=') fail(rest, "expected '=' after '" + word + "'");
    const Line text = definition_files::rest_after(rest, 1);
    if (text.text.empty()) fail(text, "expected a value after '='");
    const double value = Expression::parse(text.text, lookup, {file.path, text.number, text.column}).evaluate(values);
    const bool is_belly = fields[k].member == &BodyProportions::belly;
    if (!std::isfinite(value) || value < 0.0 || (value == 0.0 && !is_belly)) {
      std::ostringstream what;
      what << word << " is " << value << "; it must be " << (is_belly ? "0 or more" : "more than 0");
      fail(text, what.str());
    }
    body.proportions.*fields[k].member = value;
    values[1 + k] = value;
    set_on[k] = line.number;
  }
  for (std::size_t k = 0; k < field_count; ++k)
    if (!set_on[k])
      throw InputError(file.path, 0, std::string("missing field '") + fields[k].name + "' (every field must be set)");
  return body;
}

}  // namespace seqsim
