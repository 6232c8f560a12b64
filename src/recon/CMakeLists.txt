# utto_recon: depth-only reconstruction (tracking, TSDF, ray casting, meshing, metrics, and the
# Reconstructor that runs them in order). No I/O; run-record JSON values only.
add_library(utto_recon STATIC
  src/camera.cpp
  src/dense_tracker.cpp
  src/fragment_config.cpp
  src/fragment_poses.cpp
  src/gravity_frame.cpp
  src/icp.cpp
  src/mesh_cleanup.cpp
  src/mesh_extraction.cpp
  src/open3d_loader.cpp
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
target_link_libraries(utto_recon PUBLIC utto_core Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json PRIVATE utto_plugin)
utto_configure_target(utto_recon)

# utto_open3d: the plugin module that holds every call into Open3D (fragment registration and the
# pose graph, marching cubes and mesh clean-up), loaded on first use (src/open3d_bridge.hpp). The
# Open3D 0.16 library is built for baseline x86-64 (16-byte Eigen alignment; with AVX it crashed in
# ComputeFPFHFeature), so this code is compiled the same way; its only exported symbol is the
# entry point, so its Eigen and Open3D inline instantiations stay local to it and cannot be merged
# with the host-architecture ones of the rest of the build.
find_package(OpenMP REQUIRED)
utto_add_plugin(utto_open3d
                SOURCES src/fragment_registration.cpp src/fragment_config.cpp src/open3d_mesh.cpp
                        src/open3d_plugin.cpp
                LIBS Eigen3::Eigen Open3D::Open3D OpenMP::OpenMP_CXX TBB::tbb nlohmann_json::nlohmann_json
                ENTRY utto_open3d_plugin_v1)
target_include_directories(utto_open3d PRIVATE include ${PROJECT_SOURCE_DIR}/src/core/include)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(utto_open3d PRIVATE -march=x86-64)
endif()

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
