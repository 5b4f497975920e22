# pipeline: the flow graph (run_sequence), its distributed form (MPI, when found), the
# nearest-neighbour search and the progress line.
target_sources(seqsim PRIVATE
  distributed_run.cpp
  nearest_neighbors.cpp
  progress.cpp
  proxy_index.cpp
  run.cpp
  vector_rows.cpp
)
# The HNSW graph without the address sanitizer's checks (it keeps the undefined-behaviour ones):
# Debian's hnswlib 0.6.2 reads one entry past a link list to compute a prefetch address
# (hnswalg.h:214, *(datal + j + 1) at the last j), a read of a heap block's neighbour whose value
# is only prefetched, which ASan would stop on. Everything else of the search is checked.
if(SEQSIM_SANITIZE MATCHES "address")
  set_source_files_properties(proxy_index.cpp TARGET_DIRECTORY seqsim PROPERTIES COMPILE_OPTIONS "-fno-sanitize=address")
endif()
