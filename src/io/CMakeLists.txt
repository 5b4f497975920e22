# io: mesh readers, the run-directory reader, frame lists, NPY, CSV, atomic files, OBJ writer.
# fuzz/run.sh compiles some of these files on its own (its source lists name them).
target_sources(seqsim PRIVATE
  atomic_file.cpp
  csv_table.cpp
  frame_list.cpp
  mesh_reader.cpp
  npy.cpp
  obj_writer.cpp
  ply_reader.cpp
  run_directory.cpp
)
