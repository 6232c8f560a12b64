# utto_eval: evaluation computations (label sets, confusion matrices, metrics, label transfer).
# No file I/O. utto_eval_io: the readers of ground truth, label files and mapping tables.
add_library(utto_eval STATIC
  src/confusion.cpp
  src/label_set.cpp
  src/label_tables.cpp
  src/metrics.cpp
  src/transfer.cpp
)
target_include_directories(utto_eval PUBLIC include)
target_link_libraries(utto_eval PUBLIC utto_core TBB::tbb)
utto_configure_target(utto_eval)

add_library(utto_eval_io STATIC
  src/io/ground_truth.cpp
  src/io/label_files.cpp
  src/io/mappings.cpp
)
target_include_directories(utto_eval_io PUBLIC include)
target_link_libraries(utto_eval_io PUBLIC utto_eval utto_io PRIVATE nlohmann_json::nlohmann_json TBB::tbb)
utto_configure_target(utto_eval_io)
