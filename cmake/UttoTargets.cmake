# Compile settings shared by the project's own targets (never applied to dependencies).

set(UTTO_ARCH_FLAGS "")
if(UTTO_HOST_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  if(EXISTS /proc/cpuinfo)
    file(READ /proc/cpuinfo _utto_cpuinfo)
    # x86-64-v3 (AVX2 + FMA) when the build machine has it: scripts/test.sh builds in place, on the
    # machine that runs utto. (AVX-512 via -march=native trips GCC 12 false warnings in Eigen.)
    if(_utto_cpuinfo MATCHES " avx2 " AND _utto_cpuinfo MATCHES " fma ")
      set(UTTO_ARCH_FLAGS -march=x86-64-v3)
    endif()
  endif()
endif()
message(STATUS "utto: architecture flags '${UTTO_ARCH_FLAGS}'")

set(UTTO_SANITIZER_FLAGS "")
if(UTTO_SANITIZE)
  set(UTTO_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()

set(UTTO_WERROR_FLAGS "")
set(UTTO_WERROR_EXCEPTIONS "")
if(UTTO_WERROR)
  set(UTTO_WERROR_FLAGS -Werror)
  set(UTTO_WERROR_EXCEPTIONS -Wno-error=restrict)
endif()

# utto_configure_target(<target>): warnings (errors with UTTO_WERROR), architecture and sanitizer
# flags, and floating point evaluated as written.
function(utto_configure_target target)
  # GCC 12 reports -Wrestrict / -Wstringop-overflow false positives inside libstdc++ at -O3
  # (GCC bugs 105329, 106199): both are off, and -Wrestrict is never an error.
  # -ffp-contract=off: GCC's default (fast) fuses a * b + c into one FMA wherever it finds the
  # pattern after inlining, and may fuse differently in two inlined copies of the same loop body
  # (TBB's start_for runs a range either directly or after splitting it: two copies); which copy
  # runs depends on thread timing, so results differed from run to run by an ulp and spread from
  # there. Off, every expression rounds as written: the same result in every copy, on every run,
  # with and without FMA hardware. Explicit FMA (intrinsics, std::fma, Eigen's kernels) is kept.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic ${UTTO_WERROR_FLAGS} -Wshadow -Wnon-virtual-dtor
                                           ${UTTO_WERROR_EXCEPTIONS} -Wno-restrict -Wno-stringop-overflow
                                           -ffp-contract=off ${UTTO_ARCH_FLAGS} ${UTTO_SANITIZER_FLAGS})
  if(UTTO_SANITIZE)
    target_link_options(${target} PRIVATE ${UTTO_SANITIZER_FLAGS})
  endif()
endfunction()

# utto_add_test(<name> SOURCES ... LIBS ... [RESOURCE_LOCK <name>]): one GoogleTest executable
# registered with CTest; tests holding the same RESOURCE_LOCK never run at the same time.
# The tests of core, io, eval and models that link no pipeline form the sanitizer subset: CTest
# label `sanitizer`, all built by the target `utto_sanitizer_tests` (scripts/test.sh builds and
# runs them under ASan+UBSan without building the rest).
function(utto_add_test name)
  cmake_parse_arguments(ARG "" "RESOURCE_LOCK" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  utto_configure_target(${name})
  target_compile_definitions(${name} PRIVATE UTTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  get_filename_component(module "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  # One label per test: gtest_discover_tests splits a list-valued property into separate
  # arguments (LABELS core sanitizer sets LABELS to core alone), so the subset's label joins the
  # module's name, and `ctest -L sanitizer` / `ctest -L core` match it as the regexes they are.
  set(labels "${module}")
  if(module MATCHES "^(core|io|eval|models)$" AND NOT "utto_pipelines" IN_LIST ARG_LIBS)
    set(labels "${module}-sanitizer")
    if(NOT TARGET utto_sanitizer_tests)
      add_custom_target(utto_sanitizer_tests)
    endif()
    add_dependencies(utto_sanitizer_tests ${name})
  endif()
  set(lock)
  if(ARG_RESOURCE_LOCK)
    set(lock RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "UTTO_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS "${labels}" ${lock})
endfunction()

# The folder the plugin modules are built into: next to the utto binary.
set(UTTO_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/apps/utto)

# utto_add_plugin(<target> SOURCES ... LIBS ... ENTRY <symbol>): a module (dlopen-ed, never linked)
# whose only exported symbol is ENTRY; the static utto libraries it links stay local to it.
function(utto_add_plugin name)
  cmake_parse_arguments(P "" "ENTRY" "SOURCES;LIBS" ${ARGN})
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE ${P_LIBS})
  utto_configure_target(${name})
  set(map ${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  file(WRITE ${map} "{\n  global: ${P_ENTRY};\n  local: *;\n};\n")
  target_compile_options(${name} PRIVATE -fvisibility=hidden -fvisibility-inlines-hidden)
  target_link_options(${name} PRIVATE "LINKER:--version-script=${map}" "LINKER:--exclude-libs,ALL"
                      "LINKER:--no-undefined")
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${UTTO_PLUGIN_OUTPUT_DIR}
                                           LINK_DEPENDS ${map})
  if(NOT TARGET utto_plugins)
    add_custom_target(utto_plugins)
  endif()
  add_dependencies(utto_plugins ${name})
endfunction()
