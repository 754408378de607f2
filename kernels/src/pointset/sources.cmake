# Sources of the point-set kernels (curl correction, PGP, extraction).
set(HEXFLOW_POINTSET_SOURCES
)
