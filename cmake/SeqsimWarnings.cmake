# Warnings and sanitizers on our own targets only (no global flags).
#
# The sanitizer flags go on the library as PUBLIC options, so that every target linking it (the
# command line, the test support library, the tests, the benchmarks, and a consumer of an installed
# sanitized build) compiles and links with the same ones. They must match across translation units:
# Eigen chooses its aligned allocator by __SANITIZE_ADDRESS__ (Eigen/src/Core/util/Memory.h), so a
# matrix allocated in an unsanitized unit and freed in a sanitized one is a mismatched free, and an
# executable that loads a sanitized libseqsim needs the sanitizer runtime linked into it.
function(seqsim_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(SEQSIM_SANITIZE)
    set(scope PRIVATE)
    if(target STREQUAL "seqsim")
      set(scope PUBLIC)
    endif()
    target_compile_options(${target} ${scope} -fsanitize=${SEQSIM_SANITIZE} -fno-omit-frame-pointer)
    target_link_options(${target} ${scope} -fsanitize=${SEQSIM_SANITIZE})
  endif()
endfunction()
