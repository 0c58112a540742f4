# A renderer-like project that uses an installed povcodec exactly as the README shows:
# find_package + povcodec::core, no C++ standard of its own (the target carries what its headers
# need, so this builds in the compiler's default dialect: gnu++17 for g++ 12).
cmake_minimum_required(VERSION 3.25)
project(povcodec_consumer LANGUAGES CXX)
find_package(povcodec REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE povcodec::core)

# Every installed public header, each compiled alone in a translation unit of its own with only
# what povcodec::core carries: a header that needs more than the target's standard, or forgets
# an include, fails here.
get_target_property(povcodec_include povcodec::core INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE povcodec_headers RELATIVE ${povcodec_include} ${povcodec_include}/povcodec/*.h)
if(NOT povcodec_headers)
  message(FATAL_ERROR "no headers installed under ${povcodec_include}/povcodec")
endif()
set(header_units)
foreach(header ${povcodec_headers})
  string(MAKE_C_IDENTIFIER ${header} unit)
  set(unit ${CMAKE_CURRENT_BINARY_DIR}/headers/${unit}.cpp)
  file(WRITE ${unit} "#include \"${header}\"\n")
  list(APPEND header_units ${unit})
endforeach()
add_library(consumer_headers OBJECT ${header_units})
target_link_libraries(consumer_headers PRIVATE povcodec::core)
