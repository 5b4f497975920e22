# Library sources, one list per module (no globbing: a new file is added here on purpose).
target_sources(seqsim PRIVATE
  core/error.cpp
  core/axis.cpp
  geometry/triangle_soup.cpp
  geometry/signed_volume.cpp
  geometry/surface_sampler.cpp
  geometry/primitives.cpp
  io/mesh_reader.cpp
  io/ply_reader.cpp
  io/frame_list.cpp
  io/atomic_file.cpp
  io/npy.cpp
  io/obj_writer.cpp
  io/csv_table.cpp
  io/run_directory.cpp
  similarity/metrics.cpp
  descriptors/frame_context.cpp
  descriptors/descriptor.cpp
  descriptors/sampled_histogram.cpp
  descriptors/d2_shape_distribution.cpp
  descriptors/d1_shape_distribution.cpp
  descriptors/surface_shell_histogram.cpp
  descriptors/family.cpp
  descriptors/families.cpp
  descriptors/registry.cpp
  pipeline/progress.cpp
  pipeline/run.cpp
  output/run_outputs.cpp
  output/eval_outputs.cpp
)
# Descriptor families that bring geometry of their own (voxels, rays) list their files here.
include(descriptors/volume_histogram_sources.cmake OPTIONAL)
include(descriptors/pose_oblivious_sources.cmake OPTIONAL)
include(descriptors/spectral_sources.cmake OPTIONAL)
include(descriptors/template_sources.cmake OPTIONAL)
include(transitions/sources.cmake OPTIONAL)
include(sequences/sources.cmake OPTIONAL)
include(evaluation/sources.cmake OPTIONAL)

# The thin command line.
add_executable(seqsim_cli
  app/main.cpp
  app/run_command.cpp
  app/generate_command.cpp
  app/eval_command.cpp
  app/transition_options.cpp
  app/transitions_command.cpp
  app/plot_command.cpp
)
target_compile_definitions(seqsim_cli PRIVATE SEQSIM_SOURCE_VIZ_DIR="${PROJECT_SOURCE_DIR}/viz")
set_target_properties(seqsim_cli PROPERTIES OUTPUT_NAME seqsim RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(seqsim_cli PRIVATE seqsim Boost::program_options)
seqsim_target_defaults(seqsim_cli)
