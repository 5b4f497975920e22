# transitions: clip layout, transition search, motion graph (seqsim transitions, path).
target_sources(seqsim PRIVATE
  clip_layout.cpp
  floor_alignment.cpp
  motion_graph.cpp
  run_transitions.cpp
  transition_search.cpp
)
