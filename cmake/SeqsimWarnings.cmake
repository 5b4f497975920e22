# Warnings and sanitizers on our own targets only (no global flags).
function(seqsim_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(SEQSIM_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${SEQSIM_SANITIZE} -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${SEQSIM_SANITIZE})
  endif()
endfunction()
