# Sources of the point-set kernels (curl correction, PGP, extraction).
set(HEXFLOW_POINTSET_SOURCES
  src/pointset/mesh_triangles.cpp
  src/pointset/edge_transport.cpp
  src/pointset/param_singularities.cpp
  src/pointset/curl_correction.cpp
  src/pointset/pgp.cpp
  src/pointset/cell_table.cpp
  src/pointset/spatial_hash.cpp
  src/pointset/extraction.cpp
)
