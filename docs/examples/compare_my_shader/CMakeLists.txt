# A program of the user's, built against the installed tessera: its own technique compared with
# its GLSL on the machine's OpenGL (docs/debugging.md).
cmake_minimum_required(VERSION 3.20)
project(compare_my_shader CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(tessera REQUIRED COMPONENTS glref)
add_executable(compare_my_shader main.cpp)
target_link_libraries(compare_my_shader PRIVATE tessera::glscene)
