#include "seqsim/descriptors/parameters.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

std::string number_text(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == std::floor(value) && std::abs(value) < 1e15) return std::to_string(static_cast<long long>(value));
  std::ostringstream out;
  out << value;
  return out.str();
}

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
}

/// Whether \p text starts with NAME.field= (both non-empty, of name characters).
bool starts_assignment(std::string_view text) {
  std::size_t k = 0;
  while (k < text.size() && is_name_char(text[k])) ++k;
  if (k == 0 || k >= text.size() || text[k] != '.') return false;
  const std::size_t field = ++k;
  while (k < text.size() && is_name_char(text[k])) ++k;
  return k > field && k < text.size() && text[k] == '=';
}

}  // namespace

bool Range::contains(double value) const {
  if (or_zero && value == 0.0) return true;
  const bool above = min_open ? value > min : value >= min;
  const bool below = max_open ? value < max : value <= max;
  return above && below;
}

std::string Range::text() const {
  std::string interval;
  const bool bounded_below = !std::isinf(min), bounded_above = !std::isinf(max);
  if (bounded_below && !bounded_above)
    interval = min == 0.0 && min_open ? "positive" : (min_open ? "above " : "at least ") + number_text(min);
  else if (!bounded_below && bounded_above)
    interval = (max_open ? "below " : "at most ") + number_text(max);
  else if (bounded_below && bounded_above)
    interval = std::string(min_open ? "(" : "[") + number_text(min) + ", " + number_text(max) + (max_open ? ")" : "]");
  else
    interval = "any value";
  return or_zero ? "0 or " + interval : interval;
}

std::string Parameter::constraint() const {
  switch (kind_) {
    case ParameterKind::integer: return "integer, " + range_.text();
    case ParameterKind::real: return "number, " + range_.text();
    case ParameterKind::boolean: return "true|false";
    case ParameterKind::choice: {
      std::string names;
      for (const std::string& choice : choices_) names += (names.empty() ? "" : "|") + choice;
      return "one of " + names;
    }
    case ParameterKind::text: return "text";
    case ParameterKind::list: return "comma-separated list";
  }
  return "";
}

void Parameter::set(std::string_view owner, const std::string& value) const {
  const std::string problem = set_(value);
  if (problem.empty()) return;
  throw OptionError("parameter " + std::string(owner) + "." + name_ + ": '" + value + "' is " + problem + " (" +
                    constraint() + ")");
}

Parameter& ParameterList::add(std::string name, ParameterKind kind, std::string doc) {
  Parameter& p = fields_.emplace_back();
  p.name_ = std::move(name);
  p.kind_ = kind;
  p.doc_ = std::move(doc);
  return p;
}

void ParameterList::integer(std::string name, int& field, Range range, std::string doc) {
  Parameter& p = add(std::move(name), ParameterKind::integer, std::move(doc));
  p.range_ = range;
  p.get_ = [&field] { return std::to_string(field); };
  p.set_ = [&field, range](const std::string& text) {
    int parsed = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, parsed);
    if (text.empty() || ec != std::errc() || ptr != end) return std::string("not an integer");
    if (!range.contains(parsed)) return std::string("out of range");
    field = parsed;
    return std::string();
  };
}

void ParameterList::real(std::string name, double& field, Range range, std::string doc) {
  Parameter& p = add(std::move(name), ParameterKind::real, std::move(doc));
  p.range_ = range;
  p.get_ = [&field] {  // the shortest text that reads back as the same double
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, field);
    return std::string(buffer, result.ptr);
  };
  p.set_ = [&field, range](const std::string& text) {
    double parsed = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, parsed);
    if (text.empty() || ec != std::errc() || ptr != end) return std::string("not a number");
    if (!std::isfinite(parsed) || (parsed != 0.0 && !std::isnormal(parsed)))
      return std::string("not a finite number of normal magnitude");
    if (!range.contains(parsed)) return std::string("out of range");
    field = parsed;
    return std::string();
  };
}

void ParameterList::boolean(std::string name, bool& field, std::string doc) {
  Parameter& p = add(std::move(name), ParameterKind::boolean, std::move(doc));
  p.get_ = [&field] { return std::string(field ? "true" : "false"); };
  p.set_ = [&field](const std::string& text) {
    if (text == "true" || text == "1" || text == "yes" || text == "on") {
      field = true;
    } else if (text == "false" || text == "0" || text == "no" || text == "off") {
      field = false;
    } else {
      return std::string("not a boolean");
    }
    return std::string();
  };
}

void ParameterList::text(std::string name, std::string& field, std::string doc) {
  Parameter& p = add(std::move(name), ParameterKind::text, std::move(doc));
  p.get_ = [&field] { return field; };
  p.set_ = [&field](const std::string& text) {
    field = text;
    return std::string();
  };
}

void ParameterList::list(std::string name, std::vector<std::string>& field, std::string doc) {
  Parameter& p = add(std::move(name), ParameterKind::list, std::move(doc));
  p.get_ = [&field] { return join_commas(field); };
  p.set_ = [&field](const std::string& text) {
    std::vector<std::string> items = text.empty() ? std::vector<std::string>{} : split_commas(text);
    for (const std::string& item : items)
      if (item.empty()) return std::string("a list with an empty item");
    field = std::move(items);
    return std::string();
  };
}

const Parameter* ParameterList::find(std::string_view name) const {
  for (const Parameter& p : fields_)
    if (p.name() == name) return &p;
  return nullptr;
}

std::string ParameterList::names() const {
  std::string out;
  for (const Parameter& p : fields_) out += (out.empty() ? "" : ", ") + p.name();
  return out;
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items(1);
  for (const char c : text) {
    if (c == ',')
      items.emplace_back();
    else
      items.back() += c;
  }
  return items;
}

std::string join_commas(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t k = 0; k < items.size(); ++k) out += (k ? "," : "") + items[k];
  return out;
}

std::vector<std::string> option_list_items(const std::string& option, const std::vector<std::string>& values) {
  std::vector<std::string> items;
  for (const std::string& value : values)
    for (std::string& item : split_commas(value)) {
      if (item.empty()) throw OptionError("--" + option + " " + value + ": an empty item in the comma-separated list");
      items.push_back(std::move(item));
    }
  if (items.empty()) throw OptionError("--" + option + ": no item given");
  return items;
}

std::vector<std::string> split_assignments(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t k = 0; k <= text.size(); ++k) {
    if (k < text.size() && (text[k] != ',' || !starts_assignment(std::string_view(text).substr(k + 1)))) continue;
    if (k > start) parts.push_back(text.substr(start, k - start));
    start = k + 1;
  }
  return parts;
}

}  // namespace seqsim
