# The parallel kernels' tests under ThreadSanitizer (HEXFLOW_SANITIZE=thread, oneTBB itself
# built with TSan: scripts/build-tbb-tsan.sh): CSR assembly and CG, the spatial hash
# and the extraction, CGMN's colour-parallel sweeps in the curl correction, template matching
# and the selection in lanes (and the lane scheduler it runs on). The same test sources
# as the other passes, gathered into one executable that needs no pipeline and no CLI.
hexflow_add_test(test_tsan_kernels
  ../engine/test_lanes.cpp
  ../kernels/test_sparse.cpp
  ../kernels/test_cgmn.cpp
  ../pointset/test_curl_correction.cpp
  ../pointset/test_spatial_hash.cpp
  ../pointset/pointset_fixture.cpp
  ../pointset/test_extraction.cpp
  ../recombine/grid_generator.cpp
  ../recombine/test_matching.cpp
  ../recombine/test_selection.cpp
)
# (kernels/src: the selection's test reads its private cell-shape header.)
target_include_directories(test_tsan_kernels PRIVATE ../pointset ../recombine ${PROJECT_SOURCE_DIR}/kernels/src)
target_link_libraries(test_tsan_kernels PRIVATE hexflow::kernels hexflow::datasets)
