include(CMakePackageConfigHelpers)
install(TARGETS seqsim seqsim_cli EXPORT seqsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The public API only: include/seqsim/. Private headers live in src/<module>/ and are not installed.
install(DIRECTORY include/seqsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(PROGRAMS viz/plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seqsim/viz)
install(DIRECTORY viz/viewer DESTINATION ${CMAKE_INSTALL_DATADIR}/seqsim/viz)
# The definitions a user edits (motions, bodies, clip manifests) and their README, to copy from;
# the program has the built-in ones embedded and does not read these.
install(DIRECTORY sequences/ DESTINATION ${CMAKE_INSTALL_DATADIR}/seqsim/sequences)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/seqsim/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/seqsim)
install(EXPORT seqsimTargets NAMESPACE seqsim::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seqsim)
configure_package_config_file(cmake/seqsimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/seqsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seqsim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/seqsimConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/seqsimConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/seqsimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seqsim)
