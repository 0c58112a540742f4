# Thin front ends: one file per subcommand, each a setupX/run pair over the core library. The
# commands are a library of their own, so that the unit tests run them and check their output;
# the executable is main.cpp over it.
file(GLOB POVCODEC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM POVCODEC_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(povcodec_cli STATIC ${POVCODEC_CLI_SOURCES})
target_include_directories(povcodec_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The image layer's headers only: the executable links the module loader
# (povcodec_image_loaded), the tests the encoders themselves (povcodec_image).
target_include_directories(povcodec_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/image)
target_link_libraries(povcodec_cli PUBLIC povcodec::core CLI11::CLI11
                                   PRIVATE nlohmann_json::nlohmann_json)

add_executable(povcodec main.cpp)
target_link_libraries(povcodec PRIVATE povcodec_cli povcodec_image_loaded)
target_compile_definitions(povcodec PRIVATE POVCODEC_VERSION="${PROJECT_VERSION}")
# The C++ runtime linked in: loading and relocating libstdc++.so (and its iostreams' set-up) is
# paid at every start, which a script running povcodec over many maps pays for each. The image
# module keeps the shared one that OpenEXR needs; only data crosses its table
# (src/image/image_codecs.h). Not in sanitizer builds, whose runtime must replace operator new
# and delete.
option(POVCODEC_STATIC_CXX_RUNTIME "Link libstdc++ and libgcc into the povcodec executable" ON)
if(POVCODEC_STATIC_CXX_RUNTIME AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(povcodec PRIVATE -static-libstdc++ -static-libgcc)
endif()
# build/povcodec, where the README and the scripts look for it.
set_target_properties(povcodec PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS povcodec RUNTIME DESTINATION bin)

# The man pages povcodec(1) and povcodec-CMD(1), made by help2man from the --help of the binary
# just built (man/make_man_pages.sh), so they cannot say other than --help; build/man/.
include(GNUInstallDirs)
find_program(HELP2MAN help2man)
if(NOT HELP2MAN)
  message(FATAL_ERROR "help2man not found: it makes the man pages from --help (tools/dev.sh deps installs it)")
endif()
set(POVCODEC_MAN_DIR ${CMAKE_BINARY_DIR}/man)
add_custom_command(
  OUTPUT ${POVCODEC_MAN_DIR}/povcodec.1
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man/make_man_pages.sh $<TARGET_FILE:povcodec> ${POVCODEC_MAN_DIR}
  DEPENDS povcodec man/make_man_pages.sh man/povcodec.h2m man/command.h2m
  COMMENT "Man pages from povcodec --help (help2man)"
  VERBATIM)
add_custom_target(povcodec_man_pages ALL DEPENDS ${POVCODEC_MAN_DIR}/povcodec.1)
install(DIRECTORY ${POVCODEC_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
# Bash completion: reads the commands and options from the installed binary's --help.
install(FILES completion/povcodec.bash RENAME povcodec
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
