#pragma once
/// \file
/// Which files make a sequence, and in what order.

#include <cstddef>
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

/// One clip of a clip manifest.
struct ManifestClip {
  std::string name;
  std::string pattern;              ///< as matched: a relative pattern joined to the manifest's directory
  std::size_t line = 0;             ///< 1-based line of the manifest
  std::vector<std::string> frames;  ///< expand_clip_pattern(pattern)
};

/// Reads a clip manifest (`seqsim --clips FILE`, sequences/README.md): one clip a line,
/// `NAME PATTERN`, where NAME is the first word and PATTERN the rest of the line, a glob, a
/// directory or a file as for `--clip NAME PATTERN`, relative to the manifest's directory unless
/// absolute. A '#' at the start of a line or after a blank starts a comment; blank lines are
/// skipped. A name on several lines gives one clip, as repeating --clip does.
/// \throw InputError(path, line, ...) for a line with no pattern or a pattern that matches no
///        frame file (or a match that is not a regular file); InputError(path, 0, ...) for a
///        manifest that cannot be read or lists no clip.
std::vector<ManifestClip> read_clip_manifest(const std::string& path);

}  // namespace seqsim
