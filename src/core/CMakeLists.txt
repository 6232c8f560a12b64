# utto_core: the computations. No file I/O, no logging, never exits.
add_library(utto_core STATIC
  src/augmentation.cpp
  src/cg.cpp
  src/consistency_system.cpp
  src/graph.cpp
  src/knn.cpp
  src/grid_knn.cpp
  src/feature_knn.cpp
  src/row_dots_avx512.cpp
  src/memory.cpp
  src/normals.cpp
  src/prototypes.cpp
  src/refine.cpp
  src/spatial_order.cpp
  src/reliability.cpp
  src/tta.cpp
)
target_include_directories(utto_core PUBLIC include)
target_include_directories(utto_core SYSTEM PUBLIC ${NANOFLANN_INCLUDE_DIR})
# nlohmann_json (header-only) builds the options' ToJson values; core writes no files.
target_link_libraries(utto_core PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json)
utto_configure_target(utto_core)
