# Sources of the recombination kernels (owned by kernels/src/recombine).
set(HEXFLOW_RECOMBINE_SOURCES
  src/recombine/templates.cpp
  src/recombine/matcher.cpp
  src/recombine/morton_copy.cpp
  src/recombine/quality.cpp
  src/recombine/compatibility.cpp
  src/recombine/accepted_cells.cpp
  src/recombine/selection_lanes.cpp
  src/recombine/selection.cpp
  src/recombine/assemble.cpp
)
