# The image layer: the only places that know OpenEXR (exr_image), libpng (png_image) and Cairo
# (preview: the labelled side-by-side picture `render --png` writes).
find_package(PNG REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo fontconfig)
add_library(povcodec_image STATIC exr_image.cpp png_image.cpp preview.cpp)
target_include_directories(povcodec_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(povcodec_image PUBLIC povcodec::core OpenEXR::OpenEXR PNG::PNG
                                            PkgConfig::CAIRO)
