utto_add_test(test_depth_sequence SOURCES test_depth_sequence.cpp LIBS utto_recon_io PNG::PNG)
utto_add_test(test_sens_file SOURCES test_sens_file.cpp LIBS utto_recon_io)
utto_add_test(test_tsdf_volume SOURCES test_tsdf_volume.cpp LIBS utto_recon)
utto_add_test(test_icp SOURCES test_icp.cpp LIBS utto_recon)
