#pragma once
/// \file
/// Where the generator's definitions come from: the files under sequences/ at the top of the
/// source tree (sequences/motions/NAME.motion, sequences/bodies/NAME.body), built into the
/// library at build time so the program needs no data directory, or a user's own file.

#include <string>
#include <vector>

namespace seqsim {

/// The kinds of definition file: motions/*.motion and bodies/*.body.
enum class SequenceKind { motion, body };

/// One definition file's text.
struct SequenceFile {
  std::string name;  ///< "walk" for a built-in, the file's stem ("my-walk" for dir/my-walk.motion)
  std::string path;  ///< for messages: "sequences/motions/walk.motion (built in)" or the path given
  std::string text;
  bool built_in = false;
};

/// The built-in names of \p kind, in the order the build lists them.
std::vector<std::string> built_in_names(SequenceKind kind);

/// Whether \p name_or_path is a file rather than a built-in name: it contains a '/' or ends with
/// the kind's extension (".motion", ".body").
bool names_a_file(const std::string& name_or_path, SequenceKind kind);

/// The built-in definition called \p name_or_path, or the file at that path (see names_a_file).
/// \throw OptionError for an unknown built-in name (the message lists the valid ones);
///        InputError for a file that cannot be read.
SequenceFile find_sequence_file(const std::string& name_or_path, SequenceKind kind);

}  // namespace seqsim
