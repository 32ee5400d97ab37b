cmake_minimum_required(VERSION 3.18)
project(monaca VERSION 0.1.0 LANGUAGES CXX)

option(MONACA_BUILD_TESTS "Build the C++ tests (doctest) and the consumer check" ON)
option(MONACA_BUILD_PYTHON "Build the pybind11 module monaca._core" OFF)
option(MONACA_BUILD_EXAMPLES "Build the C++ example programs" ON)
option(MONACA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MONACA_BUILD_FUZZERS "Build the libFuzzer targets under fuzz/ (clang only)" OFF)
option(MONACA_SCALAR "Compile the portable fallbacks instead of the SIMD paths (SSE2) and the
  compiler's 128-bit integer, so CI builds and tests them (scripts/sanitize.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_package(glm CONFIG REQUIRED)
find_package(Threads REQUIRED)  # convert() chooses in-betweens of key intervals in parallel
# JSON of the schedule and settings files and of glTF (cpp/src only: no public header names it).
find_package(nlohmann_json 3 REQUIRED)

if(MONACA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

file(GLOB MONACA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp)
add_library(monaca STATIC ${MONACA_SOURCES})
add_library(monaca::monaca ALIAS monaca)
target_include_directories(monaca PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(monaca PUBLIC glm::glm Threads::Threads)
target_link_libraries(monaca PRIVATE nlohmann_json::nlohmann_json)
# GLM's experimental extensions (gtx) are used for quaternion helpers.
target_compile_definitions(monaca PUBLIC GLM_ENABLE_EXPERIMENTAL GLM_FORCE_CTOR_INIT)
target_compile_options(monaca PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
if(MONACA_SCALAR)
  target_compile_definitions(monaca PRIVATE MONACA_NO_SIMD MONACA_PORTABLE_INT128)
endif()
# The core never reads errno; without it GCC and Clang vectorize loops over std::sqrt (the
# in-between solver's surrogate tables).
target_compile_options(monaca PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)

if(MONACA_BUILD_PYTHON)
  find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB MONACA_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
  pybind11_add_module(_core MODULE ${MONACA_BINDINGS})
  target_link_libraries(_core PRIVATE monaca)
  # The bindings are built in-tree with the core and share one of its private helpers
  # (cpp/src/huge_pages.hpp); installed consumers never see cpp/src.
  target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src)
  install(TARGETS _core DESTINATION monaca COMPONENT python)
endif()

if(NOT SKBUILD)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS monaca EXPORT monacaTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY cpp/include/monaca DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
  install(EXPORT monacaTargets NAMESPACE monaca:: FILE monacaTargets.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/monaca COMPONENT devel)
  configure_package_config_file(cmake/monacaConfig.cmake.in
          ${CMAKE_CURRENT_BINARY_DIR}/monacaConfig.cmake
          INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/monaca)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/monacaConfigVersion.cmake
          COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/monacaConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/monacaConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/monaca COMPONENT devel)
endif()

if(MONACA_BUILD_EXAMPLES AND NOT SKBUILD)
  file(GLOB MONACA_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp)
  foreach(src ${MONACA_EXAMPLES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE monaca)
  endforeach()
endif()

if(MONACA_BUILD_TESTS AND NOT SKBUILD)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(MONACA_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
