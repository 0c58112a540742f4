# The image layer: the only places that know OpenEXR (exr_image), libpng (png_image) and Cairo
# (preview: the labelled side-by-side picture `render --png` writes).
find_package(PNG REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo fontconfig)

# The encoders: pixels to bytes, no file and no core object code (image_codecs.h).
add_library(povcodec_image_codecs OBJECT exr_image.cpp png_image.cpp preview.cpp image_codecs.cpp)
set_target_properties(povcodec_image_codecs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(povcodec_image_codecs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(povcodec_image_codecs PUBLIC OpenEXR::OpenEXR PNG::PNG PkgConfig::CAIRO)
target_include_directories(povcodec_image_codecs
                           PRIVATE $<TARGET_PROPERTY:povcodec::core,INTERFACE_INCLUDE_DIRECTORIES>)

# The module the povcodec executable loads on its first image (image_codecs_loaded.cpp):
# build/lib/povcodec/povcodec-image.so, installed as lib/povcodec/ beside bin/. Linked with
# --no-undefined: it must not need a symbol of the executable (a sanitizer build's module does:
# the runtime is the executable's).
add_library(povcodec_image_module MODULE $<TARGET_OBJECTS:povcodec_image_codecs>)
set_target_properties(
  povcodec_image_module
  PROPERTIES PREFIX "" OUTPUT_NAME povcodec-image LIBRARY_OUTPUT_DIRECTORY
                                                  ${CMAKE_BINARY_DIR}/lib/povcodec)
target_link_libraries(povcodec_image_module PRIVATE OpenEXR::OpenEXR PNG::PNG PkgConfig::CAIRO)
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(povcodec_image_module PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS povcodec_image_module LIBRARY DESTINATION lib/povcodec)

# Images as files, with the encoders linked in: the tests and tools/image_diff.
add_library(povcodec_image STATIC image_files.cpp image_codecs_linked.cpp
                                  $<TARGET_OBJECTS:povcodec_image_codecs>)
target_include_directories(povcodec_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(povcodec_image PUBLIC povcodec::core OpenEXR::OpenEXR PNG::PNG
                                            PkgConfig::CAIRO)

# Images as files, the encoders loaded from the module: the povcodec executable.
add_library(povcodec_image_loaded STATIC image_files.cpp image_codecs_loaded.cpp)
target_include_directories(povcodec_image_loaded PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(povcodec_image_loaded PUBLIC povcodec::core ${CMAKE_DL_LIBS})
add_dependencies(povcodec_image_loaded povcodec_image_module)
