# Developer tools that link only the core library (not installed, not part of the CLI).
# tune_ring_table: the search behind the tuned16 table; its output is docs/tuned16.txt.
add_executable(tune_ring_table tune_ring_table.cpp)
target_link_libraries(tune_ring_table PRIVATE povcodec::core_private)
# image_diff: compares linear EXR renders for tools/render_impact.sh (RMSE, max, visible pixels).
add_executable(image_diff image_diff.cpp)
target_link_libraries(image_diff PRIVATE povcodec_image OpenEXR::OpenEXR)
