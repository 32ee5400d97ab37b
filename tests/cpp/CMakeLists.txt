find_package(doctest CONFIG REQUIRED)
# One test file per public header (and test_int128.cpp, test_parallel.cpp for private ones); all linked into one runner, registered per file so
# ctest reports each area separately.
file(GLOB MONACA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(monaca_tests main.cpp ${MONACA_TEST_SOURCES})
target_link_libraries(monaca_tests PRIVATE monaca doctest::doctest nlohmann_json::nlohmann_json)
# test_int128.cpp and test_parallel.cpp check private headers of the core (cpp/src).
target_include_directories(monaca_tests PRIVATE ${CMAKE_SOURCE_DIR}/cpp/src)
target_compile_definitions(monaca_tests PRIVATE
  MONACA_SHARED_MOCAP="${CMAKE_SOURCE_DIR}/../shared/mocap")
foreach(src ${MONACA_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME cpp.${name} COMMAND monaca_tests --source-file=*${name}.cpp)
endforeach()
# The installed package can be found and linked by a separate project (spec §1).
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}/consumer-check
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_SOURCE_DIR}/tests/consumer/run_consumer.cmake)
