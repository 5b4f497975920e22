#pragma once
// Line handling shared by the .motion and .body readers (private to the library).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace seqsim::definition_files {

/// One line that holds something: its comment ('#' to the end) and surrounding blanks removed.
struct Line {
  std::size_t number = 0;  ///< 1-based
  std::size_t column = 1;  ///< 1-based column of text[0] in the file's line
  std::string text;
};

/// The lines of \p text that hold something, in order (CR-LF line ends are accepted).
std::vector<Line> meaningful_lines(const std::string& text);

/// Whether \p name is a name: a letter or '_', then letters, digits, '_'.
bool is_name(std::string_view name);

/// The leading name of \p line.text (empty when it does not start with one).
std::string leading_name(const Line& line);

/// What follows the first \p length characters of \p line, leading blanks skipped, with its column.
Line rest_after(const Line& line, std::size_t length);

/// An InputError naming \p path, \p line's number and column, and \p what.
[[noreturn]] void fail(const std::string& path, const Line& line, const std::string& what);

/// Reads the text of a `description TEXT` line (\p line starts with the word) into
/// \p description; \p description_line is where an earlier one was (0: none) and becomes this
/// line. \throw InputError for a second description or one without text.
void read_description(const std::string& path, const Line& line, std::string& description,
                      std::size_t& description_line);

}  // namespace seqsim::definition_files
