utto_add_test(test_refine_pipeline SOURCES test_refine_pipeline.cpp LIBS utto_pipelines)
utto_add_test(test_reconstruct SOURCES test_reconstruct.cpp LIBS utto_pipelines)
utto_add_test(test_segment SOURCES test_segment.cpp LIBS utto_pipelines)
utto_add_test(test_privacy SOURCES test_privacy.cpp LIBS utto_pipelines)
