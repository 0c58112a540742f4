# Thin front ends: one file per subcommand, each a setup_x/run_x pair over the core library.
file(GLOB POVCODEC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(povcodec ${POVCODEC_CLI_SOURCES})
target_link_libraries(povcodec PRIVATE povcodec::core povcodec_image_loaded CLI11::CLI11
                                       nlohmann_json::nlohmann_json)
target_compile_definitions(povcodec PRIVATE POVCODEC_VERSION="${PROJECT_VERSION}")
# The C++ runtime linked in: loading and relocating libstdc++.so (and its iostreams' set-up) is
# paid at every start, which a script running povcodec over many maps pays for each (measured
# on a 2-core VM: `convert --to fs264` of a 260 KB map 13.4 -> 11.4 ms, of a 10M-photon map
# 51.3 -> 48.2 ms, medians of 31 interleaved runs). The image module keeps the shared one that
# OpenEXR needs; only data crosses its table (src/image/image_codecs.h). Not in sanitizer
# builds, whose runtime must replace operator new and delete.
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
