# Warnings, sanitizers and the instruction set on our own targets only (no global flags).
#
# The sanitizer flags go on the library as PUBLIC options, so that every target linking it (the
# command line, the test support library, the tests, the benchmarks, and a consumer of an installed
# sanitized build) compiles and links with the same ones. They must match across translation units:
# Eigen chooses its aligned allocator by __SANITIZE_ADDRESS__ (Eigen/src/Core/util/Memory.h), so a
# matrix allocated in an unsanitized unit and freed in a sanitized one is a mismatched free, and an
# executable that loads a sanitized libseqsim needs the sanitizer runtime linked into it.
# The instruction set (SEQSIM_ARCH) is PUBLIC for the same reason: Eigen's alignment and
# allocator follow the vector width (EIGEN_MAX_ALIGN_BYTES is 64 with AVX-512, 16 with SSE2), so
# every unit that passes Eigen objects to the library must be compiled for the same one.
function(seqsim_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  set(scope PRIVATE)
  if(target STREQUAL "seqsim")
    set(scope PUBLIC)
  endif()
  if(SEQSIM_ARCH)
    target_compile_options(${target} ${scope} -march=${SEQSIM_ARCH})
    # GCC 12 reports a false 'may be used uninitialized' inside Eigen's AVX-512 reductions
    # (avx512fintrin.h, thousands of lines per build); the warning stays on without SEQSIM_ARCH.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
  if(SEQSIM_SANITIZE)
    target_compile_options(${target} ${scope} -fsanitize=${SEQSIM_SANITIZE} -fno-omit-frame-pointer)
    target_link_options(${target} ${scope} -fsanitize=${SEQSIM_SANITIZE})
  endif()
endfunction()
