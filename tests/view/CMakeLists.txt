utto_add_test(test_view_base64 SOURCES test_base64.cpp LIBS utto_view)
utto_add_test(test_view_decimate SOURCES test_decimate.cpp LIBS utto_view)
utto_add_test(test_view_goals SOURCES test_goals.cpp LIBS utto_view)
utto_add_test(test_view_scene SOURCES test_view_scene.cpp LIBS utto_view)
# One headless Chromium at a time: each run is heavy, and they share the machine.
utto_add_test(test_view_page_browser SOURCES test_page_browser.cpp LIBS utto_view PNG::PNG
              RESOURCE_LOCK chromium)
utto_add_test(test_view_results_index SOURCES test_results_index.cpp LIBS utto_view)
