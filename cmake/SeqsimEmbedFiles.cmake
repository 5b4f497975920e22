# Embeds text files into the library, so the binary needs no data directory at run time.
#
#   seqsim_embed_files(TARGET ROOT OUTPUT FILES...)
#
# writes OUTPUT, a C++ source that defines the seqsim::embedded tables declared in
# src/sequences/embedded_files.hpp (each file's path relative to ROOT, its bytes as a string
# literal, and its size), and adds it to TARGET. The files are read at configure time and listed in
# CMAKE_CONFIGURE_DEPENDS, so editing one re-runs CMake and rebuilds the generated source at the
# next build; configure_file leaves OUTPUT untouched when nothing changed. The files are listed,
# not globbed, so a new one is added on purpose.
function(seqsim_embed_files target root output)
  set(definitions "")
  set(paths "")
  set(texts "")
  set(sizes "")
  set(index 0)
  foreach(relative IN LISTS ARGN)
    set(file ${root}/${relative})
    if(NOT EXISTS ${file})
      message(FATAL_ERROR "seqsim_embed_files: ${file} does not exist")
    endif()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
    file(READ ${file} hex HEX)
    file(SIZE ${file} size)
    # Every byte as a \xHH escape (so no content needs quoting), 32 bytes a line.
    string(REGEX REPLACE "(................................................................)" "\\1\"\n    \"" hex "${hex}")
    string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" bytes "${hex}")
    string(APPEND definitions "// ${relative}\nconst char file_${index}[] =\n    \"${bytes}\";\n")
    string(APPEND paths "    \"${relative}\",\n")
    string(APPEND texts "    file_${index},\n")
    string(APPEND sizes "    ${size},\n")
    math(EXPR index "${index} + 1")
  endforeach()
  set(SEQSIM_EMBEDDED_DEFINITIONS "${definitions}")
  set(SEQSIM_EMBEDDED_PATHS "${paths}")
  set(SEQSIM_EMBEDDED_TEXTS "${texts}")
  set(SEQSIM_EMBEDDED_SIZES "${sizes}")
  set(SEQSIM_EMBEDDED_COUNT ${index})
  configure_file(${CMAKE_CURRENT_FUNCTION_LIST_DIR}/embedded_files.cpp.in ${output} @ONLY)
  target_sources(${target} PRIVATE ${output})
endfunction()
