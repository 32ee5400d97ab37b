# A separate project that uses the installed library the way a game tool would.
cmake_minimum_required(VERSION 3.18)
project(monaca_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(monaca CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE monaca::monaca)
# Every installed header compiles on its own (a compile check per public header, as ACL
# has): none forgets an include, and none includes a private header of cpp/src, which is not
# installed (run_consumer.cmake checks that no header of that name was).
get_target_property(monaca_include_dirs monaca::monaca INTERFACE_INCLUDE_DIRECTORIES)
set(header_checks)
foreach(dir ${monaca_include_dirs})
  file(GLOB installed_headers ${dir}/monaca/*.hpp)
  foreach(header ${installed_headers})
    get_filename_component(name ${header} NAME_WE)
    set(check ${CMAKE_CURRENT_BINARY_DIR}/header_checks/${name}.cpp)
    file(WRITE ${check} "#include <monaca/${name}.hpp>\n")
    list(APPEND header_checks ${check})
  endforeach()
endforeach()
if(NOT header_checks)
  message(FATAL_ERROR "no installed header found in ${monaca_include_dirs}")
endif()
add_library(header_checks OBJECT ${header_checks})
target_link_libraries(header_checks PRIVATE monaca::monaca)
# The repository's glTF example, built against the installed package alone (issue 18): a
# game tool gets glTF out of C++ without Python.
if(MONACA_EXAMPLES_DIR)
  add_executable(monaca_gltf ${MONACA_EXAMPLES_DIR}/monaca_gltf.cpp)
  target_link_libraries(monaca_gltf PRIVATE monaca::monaca)
endif()
