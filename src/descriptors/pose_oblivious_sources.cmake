# Pose-oblivious signature (issue 5): DF with Embree 3, CF on the geodesic graph, DF/CF/CDF histograms.
# Paths relative to src/; included by src/CMakeLists.txt. embree and nanoflann are already linked
# PRIVATE to seqsim.
target_sources(seqsim PRIVATE
  geometry/ray_scene.cpp
  geometry/shape_diameter.cpp
  geometry/geodesic_graph.cpp
  geometry/centricity.cpp
  descriptors/pose_oblivious_values.cpp
  descriptors/df_histogram.cpp
  descriptors/cf_histogram.cpp
  descriptors/cdf_histogram.cpp
)

# Optional check against CGAL's shape diameter (Surface_mesh_segmentation sdf_values; Debian
# libcgal-dev, header-only): built only when CGAL is found, never required.
if(SEQSIM_BUILD_BENCH)
  find_package(CGAL CONFIG QUIET)
  if(CGAL_FOUND)
    add_executable(seqsim_cgal_sdf_compare ${PROJECT_SOURCE_DIR}/bench/pose_oblivious_cgal_compare.cpp)
    target_link_libraries(seqsim_cgal_sdf_compare PRIVATE seqsim CGAL::CGAL TBB::tbb)
    seqsim_target_defaults(seqsim_cgal_sdf_compare)
    set_target_properties(seqsim_cgal_sdf_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
    message(STATUS "CGAL ${CGAL_VERSION} found: building seqsim_cgal_sdf_compare")
  else()
    message(STATUS "CGAL not found: seqsim_cgal_sdf_compare (shape diameter vs CGAL) is not built")
  endif()
endif()
