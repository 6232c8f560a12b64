# Fuzz targets of the file readers (scripts/fuzz.sh runs them). fuzz_<name>.cpp defines the entry
# point LLVMFuzzerTestOneInput for one reader.
#  - Always: replay_<name>, the same entry point with a plain main (replay_main.cpp), built by the
#    project's compiler; the CTest test fuzz_replay.<name> replays regressions/<name>/ (inputs that
#    once crashed) and corpus/<name>/ (the seeds).
#  - With UTTO_FUZZ=ON and clang: fuzz_<name>, linked with libFuzzer under ASan+UBSan. The readers'
#    sources are compiled into utto_fuzz_readers with the same instrumentation, so only they (and
#    not the rest of the project) are built for fuzzing.

# name -> the library whose reader it drives (for the replay build).
set(_utto_fuzz_libs
    ply utto_io
    npy utto_io
    class_list utto_io
    sens utto_recon_io
    png16 utto_recon_io
    label_text utto_eval_io
    label_ply utto_eval_io
    label_set utto_eval_io
    tsv utto_eval_io
    scannet_aggregation utto_eval_io
    plan_json utto_pipelines
    clip_text utto_models
    clip_vocab utto_models
    ocr_json utto_ocr)

set(UTTO_FUZZ_TARGETS "")
list(LENGTH _utto_fuzz_libs _n)
math(EXPR _last "${_n} - 1")
foreach(i RANGE 0 ${_last} 2)
  math(EXPR j "${i} + 1")
  list(GET _utto_fuzz_libs ${i} name)
  list(GET _utto_fuzz_libs ${j} lib)
  list(APPEND UTTO_FUZZ_TARGETS ${name})

  add_executable(replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${lib})
  target_compile_definitions(replay_${name} PRIVATE UTTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  utto_configure_target(replay_${name})
  set(labels fuzz)
  if(lib MATCHES "^utto_(io|eval_io|models)$")
    list(APPEND labels sanitizer)
    if(TARGET utto_sanitizer_tests)
      add_dependencies(utto_sanitizer_tests replay_${name})
    endif()
  endif()
  add_test(NAME fuzz_replay.${name}
           COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "${labels}" SKIP_RETURN_CODE 77
                       ENVIRONMENT "UTTO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
set(UTTO_FUZZ_TARGETS ${UTTO_FUZZ_TARGETS} PARENT_SCOPE)

if(NOT UTTO_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "UTTO_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  return()
endif()

set(_utto_fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
set(_src ${PROJECT_SOURCE_DIR}/src)
add_library(utto_fuzz_readers STATIC
  ${_src}/core/src/memory.cpp
  ${_src}/io/src/atomic_file.cpp
  ${_src}/io/src/class_list.cpp
  ${_src}/io/src/mapped_file.cpp
  ${_src}/io/src/npy.cpp
  ${_src}/io/src/ply.cpp
  ${_src}/io/src/provenance.cpp
  ${_src}/recon/src/io/png16.cpp
  ${_src}/recon/src/io/sens_file.cpp
  ${_src}/eval/src/confusion.cpp
  ${_src}/eval/src/label_set.cpp
  ${_src}/eval/src/label_tables.cpp
  ${_src}/eval/src/io/ground_truth.cpp
  ${_src}/eval/src/io/label_files.cpp
  ${_src}/eval/src/io/mappings.cpp
  ${_src}/pipelines/src/plan_file.cpp
  ${_src}/models/src/clip_tokenizer.cpp
  ${_src}/models/src/unicode_text.cpp
  ${_src}/ocr/src/ocr_json.cpp)
target_include_directories(utto_fuzz_readers PUBLIC
  ${_src}/core/include ${_src}/io/include ${_src}/recon/include ${_src}/eval/include
  ${_src}/pipelines/include ${_src}/models/include ${_src}/ocr/include)
target_link_libraries(utto_fuzz_readers PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json ZLIB::ZLIB PNG::PNG
                      PkgConfig::ISAL)
target_compile_options(utto_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link ${_utto_fuzz_flags})

foreach(name ${UTTO_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE utto_fuzz_readers)
  target_compile_definitions(fuzz_${name} PRIVATE UTTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${_utto_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
