#The EXR writer : the only place that knows OpenEXR.
add_library(povcodec_exr STATIC exr_image.cpp)
    target_include_directories(povcodec_exr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
        target_link_libraries(povcodec_exr PUBLIC povcodec::core OpenEXR::OpenEXR)
