#include "sequences/definition_lines.hpp"

#include <algorithm>

#include "seqsim/core/error.hpp"

namespace seqsim::definition_files {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_name_char(char c) { return is_name_start(c) || (c >= '0' && c <= '9'); }

}  // namespace

std::vector<Line> meaningful_lines(const std::string& text) {
  std::vector<Line> lines;
  std::size_t number = 0;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    ++number;
    std::string_view line(text.data() + start, end - start);
    line = line.substr(0, line.find('#'));
    std::size_t first = 0;
    while (first < line.size() && is_blank(line[first])) ++first;
    std::size_t last = line.size();
    while (last > first && is_blank(line[last - 1])) --last;
    if (last > first) lines.push_back({number, first + 1, std::string(line.substr(first, last - first))});
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

bool is_name(std::string_view name) {
  if (name.empty() || !is_name_start(name.front())) return false;
  for (const char c : name)
    if (!is_name_char(c)) return false;
  return true;
}

std::string leading_name(const Line& line) {
  std::size_t end = 0;
  if (line.text.empty() || !is_name_start(line.text.front())) return {};
  while (end < line.text.size() && is_name_char(line.text[end])) ++end;
  return line.text.substr(0, end);
}

Line rest_after(const Line& line, std::size_t length) {
  std::size_t start = length;
  while (start < line.text.size() && is_blank(line.text[start])) ++start;
  return {line.number, line.column + start, line.text.substr(start)};
}

void fail(const std::string& path, const Line& line, const std::string& what) {
  throw InputError(path, line.number, what + " (column " + std::to_string(line.column) + ")");
}

void read_description(const std::string& path, const Line& line, std::string& description,
                      std::size_t& description_line) {
  const Line rest = rest_after(line, std::string_view("description").size());
  if (description_line)
    fail(path, line, "description given twice (first on line " + std::to_string(description_line) + ")");
  if (rest.text.empty() || rest.text.front() == '=')
    fail(path, rest, "expected 'description TEXT' (the rest of the line, no '=')");
  description = rest.text;
  description_line = line.number;
}

}  // namespace seqsim::definition_files
