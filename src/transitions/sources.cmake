target_sources(seqsim PRIVATE
  transitions/clip_layout.cpp
  transitions/transition_search.cpp
  transitions/motion_graph.cpp
  transitions/run_transitions.cpp
)
