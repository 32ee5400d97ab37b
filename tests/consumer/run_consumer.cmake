# ctest step: install the library into a private prefix, then configure, build and run the
# consumer project against it with find_package(monaca CONFIG REQUIRED).
set(prefix ${BUILD_DIR}/prefix)
file(REMOVE_RECURSE ${prefix})  # a fresh prefix: a header an earlier build installed must not linger
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR}/.. --prefix ${prefix} --component devel
                RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "install failed")
endif()
# The core's private headers (cpp/src: parallel.hpp, huge_pages.hpp, int128.hpp …) stay out
# of the installed package.
file(GLOB private_headers RELATIVE ${SOURCE_DIR}/cpp/src ${SOURCE_DIR}/cpp/src/*.hpp)
foreach(h ${private_headers})
  if(EXISTS ${prefix}/include/monaca/${h})
    message(FATAL_ERROR "the private header cpp/src/${h} was installed as include/monaca/${h}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${BUILD_DIR}/build -G ${GENERATOR}
                        -DCMAKE_PREFIX_PATH=${prefix} -DMONACA_EXAMPLES_DIR=${SOURCE_DIR}/examples
                RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "configuring the consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR}/build RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND ${BUILD_DIR}/build/consumer RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "the consumer program failed")
endif()
# The glTF example converts a shared capture into a GLB file (its 12-byte header checked here;
# tests/python/test_gltf.py reads such files with pygltflib).
set(clip ${SOURCE_DIR}/../shared/mocap/cmu/cgspeed_mb/05_02.bvh)
if(EXISTS ${clip})
  file(REMOVE ${BUILD_DIR}/05_02.glb)
  execute_process(COMMAND ${BUILD_DIR}/build/monaca_gltf ${clip} ${BUILD_DIR}/05_02.glb RESULT_VARIABLE r)
  if(r)
    message(FATAL_ERROR "the glTF example failed")
  endif()
  file(READ ${BUILD_DIR}/05_02.glb magic LIMIT 8 HEX)
  if(NOT magic STREQUAL "676c544602000000")
    message(FATAL_ERROR "the glTF example did not write a GLB version 2 file (header ${magic})")
  endif()
else()
  message(STATUS "../shared/mocap absent: the glTF example was built, not run")
endif()
