# The libFuzzer harnesses (MOTION_FUZZ=ON, the `fuzz` preset; run by
# scripts/fuzz.sh). Everything is compiled with -fsanitize=fuzzer-no-link and
# ASan + UBSan (the root CMakeLists.txt); each harness links libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MOTION_FUZZ needs clang (libFuzzer): configure with the `fuzz` preset")
endif()

# The server's wire checks (proto -> Trial), for the ClassifyRequest harness.
add_library(motion_fuzz_convert STATIC ${PROJECT_SOURCE_DIR}/server/convert.cpp ${PROJECT_SOURCE_DIR}/server/capture_file.cpp
                                       ${PROJECT_SOURCE_DIR}/server/client_text.cpp)
target_include_directories(motion_fuzz_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_fuzz_convert PUBLIC motion_core motion_proto)

set(MOTION_FUZZ_HARNESSES vicon_csv c3d trial_json marker_aliases checkpoint checkpoint_resealed classify_request
                          stream_chunks)
foreach(name ${MOTION_FUZZ_HARNESSES})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE motion_core motion_fuzz_convert)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE motion_core motion_fuzz_convert)
