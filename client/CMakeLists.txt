# motionctl: the command-line client of motiond.
# motion_load_test: the load generator of `motionctl bench` (no gRPC in it).
add_library(motion_load_test STATIC load_test.cpp)
target_include_directories(motion_load_test PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_load_test PUBLIC Threads::Threads)

motion_add_test(motion_load_test_tests load_test_test.cpp)
if(TARGET motion_load_test_tests)
  target_link_libraries(motion_load_test_tests PRIVATE motion_load_test)
endif()

add_executable(motionctl motionctl.cpp watch_command.cpp)
target_link_libraries(motionctl PRIVATE motion_load_test motion_core motion_export motion_render motion_proto gRPC::grpc++ CLI11::CLI11
                                        nlohmann_json::nlohmann_json)

# The real binaries over loopback (tests/service/loopback_test.sh).
if(MOTION_BUILD_TESTS)
  add_test(NAME MotionLoopback
           COMMAND ${PROJECT_SOURCE_DIR}/tests/service/loopback_test.sh $<TARGET_FILE:motiond> $<TARGET_FILE:motionctl>
                   $<TARGET_FILE:motion-lab> ${PROJECT_SOURCE_DIR}/models)
  set_tests_properties(MotionLoopback PROPERTIES TIMEOUT 600)
endif()
