# The Python package seqsim: the compiled module _seqsim (pybind11) and the pure-Python package
# around it (python/seqsim/). Built into ${PROJECT_BINARY_DIR}/python, so that
# PYTHONPATH=build/python imports it from the build tree; installed into the interpreter's
# site directory (or SEQSIM_PYTHON_INSTALL_DIR). See docs/python.md.
pybind11_add_module(_seqsim seqsim_module.cpp)
target_link_libraries(_seqsim PRIVATE seqsim)
seqsim_target_defaults(_seqsim)
set(package_dir ${PROJECT_BINARY_DIR}/python/seqsim)
set_target_properties(_seqsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
set(python_sources __init__.py _seqsim.pyi py.typed)
foreach(file ${python_sources})
  configure_file(seqsim/${file} ${package_dir}/${file} COPYONLY)
endforeach()

# Relative to the install prefix: lib/pythonX.Y/site-packages, or dist-packages for an
# interpreter that looks there (Debian's: /usr/local/lib/python3.11/dist-packages for the
# default prefix /usr/local).
if(NOT SEQSIM_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c
    "import sys, sysconfig; p = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'); print(p.replace('site-packages', 'dist-packages') if any(x.endswith('dist-packages') for x in sys.path) else p)"
    OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(SEQSIM_PYTHON_INSTALL_DIR ${platlib} CACHE STRING
    "Where cmake --install puts the seqsim Python package (relative: under the install prefix)")
endif()
if(IS_ABSOLUTE ${SEQSIM_PYTHON_INSTALL_DIR})
  set(module_dir ${SEQSIM_PYTHON_INSTALL_DIR}/seqsim)
else()
  set(module_dir ${CMAKE_INSTALL_PREFIX}/${SEQSIM_PYTHON_INSTALL_DIR}/seqsim)
endif()
file(RELATIVE_PATH module_to_lib ${module_dir} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(_seqsim PROPERTIES INSTALL_RPATH "$ORIGIN/${module_to_lib}")
install(TARGETS _seqsim LIBRARY DESTINATION ${SEQSIM_PYTHON_INSTALL_DIR}/seqsim)
foreach(file ${python_sources})
  install(FILES seqsim/${file} DESTINATION ${SEQSIM_PYTHON_INSTALL_DIR}/seqsim)
endforeach()
