# utto_recon: depth-only reconstruction (tracking, TSDF, ray casting, meshing, metrics, and the
# Reconstructor that runs them in order). No I/O; run-record JSON values only.
add_library(utto_recon STATIC
  src/camera.cpp
  src/dense_tracker.cpp
  src/fragment_registration.cpp
  src/gravity_frame.cpp
  src/icp.cpp
  src/mesh_cleanup.cpp
  src/mesh_extraction.cpp
  src/raycast.cpp
  src/reconstructor.cpp
  src/se3.cpp
  src/surface_metrics.cpp
  src/surface_maps.cpp
  src/trajectory_metrics.cpp
  src/tsdf_volume.cpp
)
target_include_directories(utto_recon PUBLIC include)
target_include_directories(utto_recon SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(utto_recon PUBLIC utto_core Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json PRIVATE Open3D::Open3D)
utto_configure_target(utto_recon)

# utto_recon_io: depth sequence readers (TUM, .sens, ScanNet/SynthRooms folders, 7-Scenes, Redwood).
add_library(utto_recon_io STATIC
  src/io/depth_sequence.cpp
  src/io/ground_truth.cpp
  src/io/png16.cpp
  src/io/sens_file.cpp
  src/io/text_matrix.cpp
)
target_include_directories(utto_recon_io PUBLIC include)
target_link_libraries(utto_recon_io PUBLIC utto_recon utto_io PRIVATE PNG::PNG ZLIB::ZLIB nlohmann_json::nlohmann_json)
utto_configure_target(utto_recon_io)

# The Open3D 0.16 library is built for baseline x86-64 (16-byte Eigen alignment); the file that
# hands Eigen objects to it is compiled the same way (with AVX it crashed in ComputeFPFHFeature).
set_source_files_properties(src/fragment_registration.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
