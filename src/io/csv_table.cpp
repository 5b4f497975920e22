#include "seqsim/io/csv_table.hpp"

#include <fstream>
#include <sstream>

#include "seqsim/core/error.hpp"

namespace seqsim {

std::optional<std::size_t> CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  return std::nullopt;
}

std::size_t CsvTable::required_column(const std::string& name) const {
  if (const auto k = column(name)) return *k;
  throw InputError(path, 1, "no column '" + name + "'");
}

CsvTable parse_csv(std::string_view text, const std::string& path) {
  CsvTable table;
  table.path = path;
  std::size_t line = 1;
  std::size_t k = 0;
  bool have_header = false;
  const auto at_record_end = [&] { return k == text.size() || text[k] == '\n' || text[k] == '\r'; };
  while (k < text.size()) {
    if (text[k] == '\n' || text[k] == '\r') {  // blank line
      if (text[k] == '\n') ++line;
      ++k;
      continue;
    }
    CsvRecord record;
    record.line = line;
    while (true) {
      std::string field;
      if (k < text.size() && text[k] == '"') {
        const std::size_t opened = line;
        ++k;
        while (true) {
          if (k == text.size()) throw InputError(path, opened, "quoted field is never closed");
          if (text[k] == '"') {
            if (k + 1 < text.size() && text[k + 1] == '"') {
              field += '"';
              k += 2;
              continue;
            }
            ++k;
            break;
          }
          if (text[k] == '\n') ++line;
          field += text[k++];
        }
        if (!at_record_end() && text[k] != ',') throw InputError(path, line, "unexpected text after a closing quote");
      } else {
        while (!at_record_end() && text[k] != ',') {
          if (text[k] == '"') throw InputError(path, line, "quote inside an unquoted field");
          field += text[k++];
        }
      }
      record.fields.push_back(std::move(field));
      if (k < text.size() && text[k] == ',') {
        ++k;
        continue;
      }
      break;
    }
    if (k < text.size() && text[k] == '\r') ++k;
    if (k < text.size() && text[k] == '\n') ++k, ++line;
    if (!have_header) {
      table.header = std::move(record.fields);
      have_header = true;
      continue;
    }
    if (record.fields.size() != table.header.size())
      throw InputError(path, record.line,
                       "expected " + std::to_string(table.header.size()) + " fields as in the header, found " +
                           std::to_string(record.fields.size()));
    table.records.push_back(std::move(record));
  }
  if (!have_header) throw InputError(path, 0, "empty CSV file: no header row");
  return table;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open CSV file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), path);
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace seqsim
