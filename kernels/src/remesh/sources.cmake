# Sources of the boundary remeshing and T' kernels (owned by kernels/src/remesh).
set(HEXFLOW_REMESH_SOURCES
)
