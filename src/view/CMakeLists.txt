# utto_view: the self-contained HTML page of run folders (`utto view`). The page template and
# script live in assets/; three.js comes from web/node_modules (scripts/install-deps.sh runs
# `npm ci --prefix web`) and is embedded at build time. Without it the module still builds and
# `utto view` says how to install it.
set(UTTO_VIEW_TEMPLATE "${CMAKE_CURRENT_SOURCE_DIR}/assets/view.html")
set(UTTO_VIEW_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/assets/view.js")
set(three_dir "${PROJECT_SOURCE_DIR}/web/node_modules/three")
set(UTTO_VIEW_THREE "${three_dir}/build/three.module.min.js")
set(UTTO_VIEW_ORBIT "${three_dir}/examples/jsm/controls/OrbitControls.js")
set(UTTO_VIEW_THREE_VERSION "")
if(EXISTS "${UTTO_VIEW_THREE}" AND EXISTS "${UTTO_VIEW_ORBIT}")
  file(READ "${three_dir}/package.json" three_package)
  string(JSON UTTO_VIEW_THREE_VERSION GET "${three_package}" version)
  message(STATUS "utto view: three.js ${UTTO_VIEW_THREE_VERSION} from web/node_modules")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${three_dir}/package.json")
else()
  message(STATUS "utto view: web/node_modules/three missing (scripts/install-deps.sh installs it); "
                 "utto view will ask for it")
  set(UTTO_VIEW_THREE "${CMAKE_CURRENT_BINARY_DIR}/empty.js")
  set(UTTO_VIEW_ORBIT "${CMAKE_CURRENT_BINARY_DIR}/empty.js")
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/empty.js" "")
endif()
configure_file(src/page_assets.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp" @ONLY)
set_source_files_properties("${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp" PROPERTIES OBJECT_DEPENDS
  "${UTTO_VIEW_TEMPLATE};${UTTO_VIEW_SCRIPT};${UTTO_VIEW_THREE};${UTTO_VIEW_ORBIT}")

add_library(utto_view STATIC
  src/base64.cpp
  src/decimate.cpp
  src/goals.cpp
  src/page.cpp
  src/trajectory.cpp
  src/view_scene.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp"
)
target_include_directories(utto_view PUBLIC include PRIVATE src)
target_link_libraries(utto_view PUBLIC utto_pipelines utto_io utto_core PRIVATE fmt::fmt)
utto_configure_target(utto_view)
