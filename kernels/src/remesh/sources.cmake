# Sources of the boundary remeshing and T' kernels (owned by kernels/src/remesh).
set(HEXFLOW_REMESH_SOURCES
  src/remesh/solid_classifier.cpp
  src/remesh/restricted_delaunay.cpp
  src/remesh/slab_delaunay.cpp
  src/remesh/refinement_distances.cpp
  src/remesh/remesh.cpp
  src/remesh/constrained_delaunay.cpp
)
