# Thin front ends: one file per subcommand, each a setup_x/run_x pair over the core library.
file(GLOB POVCODEC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(povcodec ${POVCODEC_CLI_SOURCES})
target_link_libraries(povcodec PRIVATE povcodec::core povcodec_image_loaded CLI11::CLI11
                                       nlohmann_json::nlohmann_json)
target_compile_definitions(povcodec PRIVATE POVCODEC_VERSION="${PROJECT_VERSION}")
# build/povcodec, where the README and the scripts look for it.
set_target_properties(povcodec PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS povcodec RUNTIME DESTINATION bin)
