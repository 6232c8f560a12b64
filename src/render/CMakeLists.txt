# utto_render: what draws a scene from its geometry: the pinhole camera, the Embree depth
# renderer (SynthRooms' scans, phi's views of real scenes) and the top-down rasteriser of
# per-vertex colours with its PNG writer. Scene colour never enters.
find_package(embree 3 REQUIRED)
find_package(PNG REQUIRED)

add_library(utto_render STATIC
  src/camera.cpp
  src/depth_renderer.cpp
  src/top_view.cpp
)
target_include_directories(utto_render PUBLIC include)
target_link_libraries(utto_render PUBLIC utto_core PRIVATE embree TBB::tbb PNG::PNG)
utto_configure_target(utto_render)
