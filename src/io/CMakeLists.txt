# utto_io: file formats (PLY, NPY, class lists, JSON run records) and atomic outputs.
add_library(utto_io STATIC
  src/atomic_file.cpp
  src/class_list.cpp
  src/mapped_file.cpp
  src/npy.cpp
  src/ply.cpp
  src/provenance.cpp
)
target_include_directories(utto_io PUBLIC include)
target_link_libraries(utto_io PUBLIC utto_core nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB PkgConfig::ISAL TBB::tbb)
utto_configure_target(utto_io)
