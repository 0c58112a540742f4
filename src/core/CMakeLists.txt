# The core library: codecs, map reader and writer, analysis. No CLI, no image library.
# One folder per layer: format/ (the map file), codecs/, analysis/, render/ (the gather estimate).
file(GLOB_RECURSE POVCODEC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(povcodec_core STATIC ${POVCODEC_CORE_SOURCES})
add_library(povcodec::core ALIAS povcodec_core)
target_include_directories(povcodec_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:include>
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(povcodec_core PRIVATE ZLIB::ZLIB PkgConfig::ISAL PUBLIC Threads::Threads)
set_target_properties(povcodec_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# What the public headers need (std::span, a defaulted operator==): C++20,
# carried by the installed target so a renderer built in its compiler's default dialect (g++ 12:
# gnu++17) gets it. The library itself is C++23 (the top-level CMAKE_CXX_STANDARD).
# tests/consumer builds every installed header on its own with only this.
target_compile_features(povcodec_core INTERFACE cxx_std_20)
if(POVCODEC_FUZZ)
  # Coverage feedback from the library itself, not only from the fuzz target's own file.
  target_compile_options(povcodec_core PRIVATE -fsanitize=fuzzer-no-link)
endif()

# The library's private headers (codecs/ring_code_private.h: the ring code's layout, kernel,
# caches and test hooks), for its tests and tools only: never installed.
add_library(povcodec_core_private INTERFACE)
add_library(povcodec::core_private ALIAS povcodec_core_private)
target_include_directories(povcodec_core_private INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(povcodec_core_private INTERFACE povcodec_core)

# Installable for renderers: `find_package(povcodec)` then link `povcodec::core`.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(povcodec_core PROPERTIES EXPORT_NAME core)
install(TARGETS povcodec_core EXPORT povcodecTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The installed API: the C interface, the codec interface and every codec, and what they include.
# The rest of include/povcodec (format/, analysis/, render/, io/) is the tool's, not a consumer's.
set(POVCODEC_PUBLIC_HEADERS
    c_api.h c_api_exact.h codec.h error.h expected.h vec3.h
    codecs/fibonacci.h codecs/float3.h codecs/fs264.h codecs/legacy.h codecs/octahedral.h
    codecs/ring_code.h codecs/smith.h codecs/snorm.h codecs/tuned16.h)
foreach(header ${POVCODEC_PUBLIC_HEADERS})
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES include/povcodec/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/povcodec/${dir})
endforeach()
install(EXPORT povcodecTargets NAMESPACE povcodec:: FILE povcodecTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/povcodec)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/povcodecConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/povcodecConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/povcodec)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/povcodecConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/povcodecConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/povcodecConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/povcodec)
