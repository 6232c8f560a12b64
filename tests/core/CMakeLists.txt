utto_add_test(test_augmentation SOURCES test_augmentation.cpp LIBS utto_core)
