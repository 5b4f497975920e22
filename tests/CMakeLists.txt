# Tests mirror the modules: tests/<module>/CMakeLists.txt lists that module's *_test.cpp files
# (no globbing) and calls seqsim_module_tests(<module> files...), which makes one executable,
# <module>_tests, whose Catch2 test cases are CTest tests named "<module>: <test case>", so that
# `ctest -R '^<module>:'` runs exactly that module's tests. Catch2 is found in
# cmake/SeqsimDependencies.cmake.
include(Catch)

# Shared helpers for tests: shapes, temporary directories, running the CLI, descriptor checks.
add_library(seqsim_test_support STATIC support/test_support.cpp)
target_include_directories(seqsim_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(seqsim_test_support PUBLIC seqsim Catch2::Catch2 nlohmann_json::nlohmann_json)
target_compile_definitions(seqsim_test_support PUBLIC
  SEQSIM_CLI_PATH="$<TARGET_FILE:seqsim_cli>"
  SEQSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SEQSIM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
seqsim_target_defaults(seqsim_test_support)

function(seqsim_module_tests module)
  add_executable(${module}_tests ${ARGN})
  target_link_libraries(${module}_tests PRIVATE seqsim_test_support Catch2::Catch2WithMain)
  seqsim_target_defaults(${module}_tests)
  add_dependencies(${module}_tests seqsim_cli)
  # --warn NoTests: a filter that matches nothing fails instead of passing silently.
  catch_discover_tests(${module}_tests TEST_PREFIX "${module}: " EXTRA_ARGS --warn NoTests
    PROPERTIES ENVIRONMENT "SEQSIM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

# core has no test folder: other modules' tests exercise it (the error types and ProductCache
# throughout). output's run and eval files are tested in pipeline:, app: and evaluation:, its
# animation exporters in output:.
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(similarity)
add_subdirectory(descriptors)
add_subdirectory(pipeline)
add_subdirectory(sequences)
add_subdirectory(evaluation)
add_subdirectory(transitions)
add_subdirectory(output)
add_subdirectory(app)

# The library installs, with only its public headers, and another CMake project finds it.
add_test(NAME "install: find_package(seqsim) from another project"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/install-test)

# Real clients of the animation exports (tests/clients): Blender imports the point caches and
# the glTF file, the Khronos validator checks the glTF files. Skipped (exit 77) where the client
# is not installed; `bash quickstart.sh test` installs both.
foreach(client blender gltf-validator)
  add_test(NAME "clients: ${client} on the exported animations"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients/clients_test.sh ${client} $<TARGET_FILE:seqsim_cli>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/clients-${client} ${PROJECT_BINARY_DIR}/npm/node_modules)
  set_tests_properties("clients: ${client} on the exported animations" PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# The interactive page (seqsim view) in headless Chromium through Selenium, with Debian's
# interpreter (python3-selenium installs there). Skipped (exit 77) where Chromium, its driver or
# Selenium is missing; `bash quickstart.sh test` installs them. Screenshots in viewer/screenshots.
find_program(SEQSIM_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SEQSIM_SYSTEM_PYTHON)
  add_test(NAME "viewer: seqsim view in headless Chromium"
    COMMAND ${SEQSIM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.py $<TARGET_FILE:seqsim_cli>
            ${CMAKE_CURRENT_BINARY_DIR}/viewer)
  set_tests_properties("viewer: seqsim view in headless Chromium" PROPERTIES SKIP_RETURN_CODE 77)
endif()

# mpirun -np P seqsim ... against one process, byte for byte, and the failure cases, with
# Debian's interpreter (any Python 3 would do). Only where the build found MPI and mpirun.
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE AND SEQSIM_SYSTEM_PYTHON)
  foreach(case every-descriptor modes failures)
    add_test(NAME "mpi: mpirun ${case}"
      COMMAND ${SEQSIM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.py $<TARGET_FILE:seqsim_cli>
              ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/mpi-${case} ${case})
  endforeach()
endif()

# The Python package (python/) against the command line, with pytest, in the interpreter the
# bindings were built for. Skipped (exit 77) where pytest is missing; quickstart installs it.
if(SEQSIM_BUILD_PYTHON)
  add_test(NAME "python: the seqsim package against the command line"
    COMMAND bash -c "'${Python_EXECUTABLE}' -c 'import pytest' 2>/dev/null || { echo 'SKIPPED: pytest is not installed for ${Python_EXECUTABLE} (apt-get install python3-pytest)'; exit 77; }; exec '${Python_EXECUTABLE}' -m pytest -q -p no:cacheprovider '${CMAKE_CURRENT_SOURCE_DIR}/python'")
  set_tests_properties("python: the seqsim package against the command line" PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SEQSIM_CLI=$<TARGET_FILE:seqsim_cli>;SEQSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
