# A separate project that uses the installed library the way a game tool would.
cmake_minimum_required(VERSION 3.18)
project(monaca_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(monaca CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE monaca::monaca)
# The repository's glTF example, built against the installed package alone (issue 18): a
# game tool gets glTF out of C++ without Python.
if(MONACA_EXAMPLES_DIR)
  add_executable(monaca_gltf ${MONACA_EXAMPLES_DIR}/monaca_gltf.cpp)
  target_link_libraries(monaca_gltf PRIVATE monaca::monaca)
endif()
