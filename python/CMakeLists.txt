# The `utto` Python module (pybind11, Debian's python3 and numpy), built into build/python/utto/
# next to its pure-Python files so that PYTHONPATH=build/python imports it; `cmake --install`
# puts the package where Debian's python3 finds it.
# Debian's interpreter (its numpy, and the site folder cmake --install targets), not another
# python3 that may come first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set(UTTO_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/utto)
pybind11_add_module(_utto src/module.cpp)
target_include_directories(_utto PRIVATE ${PROJECT_SOURCE_DIR}/apps/utto)
target_include_directories(_utto SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(_utto PRIVATE utto_pipelines spdlog::spdlog fmt::fmt)
set_target_properties(_utto PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${UTTO_PYTHON_DIR})
utto_configure_target(_utto)
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(utto/${f} ${UTTO_PYTHON_DIR}/${f} COPYONLY)
endforeach()
add_dependencies(_utto utto_plugins)

# Debian's python3 finds packages in /usr/lib/python3/dist-packages (the system's) and
# PREFIX/lib/python3.X/dist-packages (e.g. /usr/local, the default prefix).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(UTTO_PYTHON_INSTALL_DIR lib/python3/dist-packages)
else()
  set(UTTO_PYTHON_INSTALL_DIR lib/python3.${Python3_VERSION_MINOR}/dist-packages)
endif()
install(TARGETS _utto LIBRARY DESTINATION ${UTTO_PYTHON_INSTALL_DIR}/utto)
install(FILES utto/__init__.py utto/__init__.pyi utto/py.typed DESTINATION ${UTTO_PYTHON_INSTALL_DIR}/utto)

if(UTTO_BUILD_TESTS)
  add_test(NAME PythonBindings
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(PythonBindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;UTTO_BINARY=$<TARGET_FILE:utto>"
    LABELS python TIMEOUT 600)
endif()
