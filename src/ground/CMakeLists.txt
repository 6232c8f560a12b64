# utto_ground: semantic goal grounding on a labelled geometry-only map (docs/method.md §4): floor,
# top-down navigation grid, class components, goal poses, the top-down picture. No file I/O.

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
target_link_libraries(utto_ground PUBLIC utto_core PRIVATE utto_opencv)
utto_configure_target(utto_ground)
