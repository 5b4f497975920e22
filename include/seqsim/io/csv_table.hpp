#pragma once
/// \file
/// The CSV files seqsim writes and reads back (frames.csv, transitions.csv, playlists): RFC 4180,
/// a header row, fields optionally quoted ("" inside quotes is a quote; quoted fields may hold
/// commas and line breaks).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace seqsim {

struct CsvRecord {
  std::vector<std::string> fields;
  std::size_t line = 0;  ///< 1-based line where the record starts
};

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<CsvRecord> records;

  /// Position of the column named \p name, if any.
  std::optional<std::size_t> column(const std::string& name) const;
  /// Position of the column named \p name. \throw InputError naming the file.
  std::size_t required_column(const std::string& name) const;
};

/// Parses CSV text; LF or CRLF line ends, a final line end optional, blank lines skipped.
/// \p path only names the source in messages.
/// \throw InputError naming path and line: an unterminated quote, text after a closing quote,
/// a record with another field count than the header, no header.
CsvTable parse_csv(std::string_view text, const std::string& path);

/// Reads and parses a CSV file. \throw InputError.
CsvTable read_csv(const std::string& path);

/// RFC 4180 quoting of one field: quoted only when it holds a comma, quote or line break.
std::string csv_field(const std::string& text);

}  // namespace seqsim
