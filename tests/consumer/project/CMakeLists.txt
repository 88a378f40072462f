# A user's own project calling core and ps_analysis through the installed package.
cmake_minimum_required(VERSION 3.20)
project(syncseg_consumer LANGUAGES CXX)
find_package(syncseg 0.1 REQUIRED)
add_executable(syncseg_consumer main.cpp)
target_link_libraries(syncseg_consumer PRIVATE syncseg::core syncseg::ps_analysis)
