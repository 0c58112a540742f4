# A renderer-like project that uses an installed povcodec: find_package + povcodec::core.
cmake_minimum_required(VERSION 3.25)
project(povcodec_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 23)
find_package(povcodec REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE povcodec::core)
