# utto_synth: procedural labelled rooms, camera trajectories (rendered with utto_render) and a
# structured-light noise model. No file I/O (the writer lives in utto_synth_io).
find_package(embree 3 REQUIRED)
find_package(PNG REQUIRED)

add_library(utto_synth STATIC
  src/mesh_builder.cpp
  src/layout.cpp
  src/furniture.cpp
  src/clutter.cpp
  src/room_shell.cpp
  src/room_generator.cpp
  src/sensor_noise.cpp
  src/trajectory.cpp
  src/view_planner.cpp
  src/observable_surface.cpp
  src/scanned_surface.cpp
  src/text_items.cpp
  src/audit_rgb.cpp
)
target_include_directories(utto_synth PUBLIC include)
target_link_libraries(utto_synth PUBLIC utto_render utto_core PRIVATE embree TBB::tbb utto_opencv)
utto_configure_target(utto_synth)

# utto_synth_io: the ScanNet-layout writer (16-bit PNG depth, pose/intrinsic text, scene.json).
add_library(utto_synth_io STATIC
  src/depth_png.cpp
  src/scannet_export.cpp
)
target_include_directories(utto_synth_io PUBLIC include)
target_link_libraries(utto_synth_io PUBLIC utto_synth utto_io nlohmann_json::nlohmann_json PRIVATE PNG::PNG)
utto_configure_target(utto_synth_io)
