# libseqsim's sources, one list per module: src/<module>/CMakeLists.txt lists every .cpp of its
# folder (no globbing: a new file is added to its module's list on purpose). Public headers are
# include/seqsim/<module>/*.hpp and are installed; a header next to its .cpp in src/<module>/ is
# private to the library (included as "<module>/x.hpp") and is not installed.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(similarity)
add_subdirectory(descriptors)
add_subdirectory(pipeline)
add_subdirectory(output)
add_subdirectory(sequences)
add_subdirectory(evaluation)
add_subdirectory(transitions)

# The thin command line (the seqsim executable).
add_subdirectory(app)
