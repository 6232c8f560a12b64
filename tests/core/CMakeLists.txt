utto_add_test(test_augmentation SOURCES test_augmentation.cpp LIBS utto_core)
utto_add_test(test_knn SOURCES test_knn.cpp LIBS utto_core)
utto_add_test(test_graph SOURCES test_graph.cpp LIBS utto_core)
utto_add_test(test_cg SOURCES test_cg.cpp LIBS utto_core)
utto_add_test(test_tta SOURCES test_tta.cpp LIBS utto_core)
utto_add_test(test_refine SOURCES test_refine.cpp LIBS utto_core)
# The k-NN tests also check the internal grid path directly.
target_include_directories(test_knn PRIVATE ${PROJECT_SOURCE_DIR}/src/core/src)
target_include_directories(test_tta PRIVATE ${PROJECT_SOURCE_DIR}/src/core/src)
