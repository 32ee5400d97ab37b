# libFuzzer targets (issue 10), built by -DMONACA_BUILD_FUZZERS=ON with clang. The library is
# instrumented as well (coverage + ASan + UBSan), so configure a build directory of its own
# (scripts/fuzz.sh uses build/fuzz). UBSan reports abort (-fno-sanitize-recover), so
# libFuzzer sees every one as a crash.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MONACA_BUILD_FUZZERS needs clang with libFuzzer "
                      "(e.g. CC=clang-14 CXX=clang++-14; Debian: clang-14 libclang-rt-14-dev)")
endif()

set(MONACA_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
target_compile_options(monaca PRIVATE ${MONACA_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)

foreach(name fuzz_bvh fuzz_schedule fuzz_gltf)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE monaca)
  target_compile_options(${name} PRIVATE ${MONACA_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
