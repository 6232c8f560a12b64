utto_add_test(test_ply SOURCES test_ply.cpp LIBS utto_io)
utto_add_test(test_npy SOURCES test_npy.cpp LIBS utto_io)
utto_add_test(test_class_list SOURCES test_class_list.cpp LIBS utto_io)
utto_add_test(test_atomic_file SOURCES test_atomic_file.cpp LIBS utto_io ZLIB::ZLIB)
