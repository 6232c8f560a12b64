utto_add_test(test_ground_grounder SOURCES test_grounder.cpp LIBS utto_ground)
utto_add_test(test_ground_pipeline SOURCES test_ground_pipeline.cpp LIBS utto_pipelines)
target_compile_definitions(test_ground_pipeline PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_ground_pipeline utto)
