# The image writers: the only places that know OpenEXR (exr_image) and libpng (png_image).
find_package(PNG REQUIRED)
add_library(povcodec_exr STATIC exr_image.cpp png_image.cpp)
target_include_directories(povcodec_exr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(povcodec_exr PUBLIC povcodec::core OpenEXR::OpenEXR PNG::PNG)
