# utto_ground: semantic goal grounding on a labelled geometry-only map (docs/method.md §4): floor,
# top-down navigation grid, class components, goal poses, the top-down picture. No file I/O.
# OpenCV's core and imgproc (Debian libopencv-{core,imgproc}-dev ship no CMake package file).
find_path(UTTO_OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(UTTO_OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(UTTO_OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)

add_library(utto_ground STATIC
  src/components.cpp
  src/goals.cpp
  src/grid.cpp
  src/grounder.cpp
  src/options.cpp
  src/query.cpp
  src/render.cpp
)
target_include_directories(utto_ground PUBLIC include)
target_include_directories(utto_ground SYSTEM PRIVATE ${UTTO_OPENCV_INCLUDE_DIR})
target_link_libraries(utto_ground PUBLIC utto_core PRIVATE ${UTTO_OPENCV_IMGPROC_LIBRARY}
                      ${UTTO_OPENCV_CORE_LIBRARY})
utto_configure_target(utto_ground)
