# The core library: codecs, map reader and writer, analysis. No CLI, no image library.
file(GLOB POVCODEC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/codecs/*.cpp)
add_library(povcodec_core STATIC ${POVCODEC_CORE_SOURCES})
add_library(povcodec::core ALIAS povcodec_core)
target_include_directories(povcodec_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:include>)
target_link_libraries(povcodec_core PRIVATE ZLIB::ZLIB PUBLIC Threads::Threads)
set_target_properties(povcodec_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
