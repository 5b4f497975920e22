#pragma once
// The files of sequences/ built into the library (private to it): defined by the source that
// seqsim_embed_files (cmake/SeqsimEmbedFiles.cmake) generates, listed in the order given there.

#include <cstddef>

namespace seqsim::embedded {

extern const std::size_t file_count;
extern const char* const file_paths[];  ///< relative to sequences/, e.g. "motions/walk.motion"
extern const char* const file_texts[];  ///< each file's bytes, NUL-terminated
extern const std::size_t file_sizes[];  ///< bytes, without the NUL

}  // namespace seqsim::embedded
