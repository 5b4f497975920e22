# core: typed exceptions and Axis (random.hpp, frame_status.hpp and product_cache.hpp are header-only).
target_sources(seqsim PRIVATE
  axis.cpp
  error.cpp
)
