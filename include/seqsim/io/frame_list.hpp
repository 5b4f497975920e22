#pragma once
/// \file
/// Which files make a sequence, and in what order.

#include <string>
#include <vector>

namespace seqsim {

/// Natural, numeric-aware order: runs of digits compare as numbers, so "2.obj" < "10.obj"
/// and "run.obj.9" < "run.obj.10"; ties (e.g. "01" vs "1") fall back to plain comparison.
bool natural_less(const std::string& a, const std::string& b);

/// Expands the given arguments into frame files: a directory contributes all mesh files in it
/// (.obj, .off, .ply; hidden files such as macOS's `._x.obj` skipped), a file stands for itself.
/// Sorted in natural order unless \p keep_order. A path that does not exist is kept: reading it
/// fails as that frame.
/// \throw InputError for a directory with no mesh files, or a frame path that exists but is not
/// a regular file (a directory named like a mesh file, a FIFO, a device).
std::vector<std::string> collect_frame_paths(const std::vector<std::string>& arguments, bool keep_order);

/// The clip a frame belongs to when none is named: its directory as given ("." when none),
/// so `seqsim walk/*.obj run/*.obj` makes two clips, walk and run.
std::string default_clip_name(const std::string& path);

/// The frames of one named clip: \p pattern is a shell glob (quoted so the shell leaves it), a
/// directory or a file; the matches in natural order.
/// \throw InputError when nothing matches, or a match is not a regular file.
std::vector<std::string> expand_clip_pattern(const std::string& pattern);

}  // namespace seqsim
