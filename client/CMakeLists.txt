# motionctl: the command-line client of motiond.
add_executable(motionctl motionctl.cpp)
target_link_libraries(motionctl PRIVATE motion_core motion_render motion_proto gRPC::grpc++ CLI11::CLI11
                                        nlohmann_json::nlohmann_json)

# The real binaries over loopback (tests/service/loopback_test.sh).
if(MOTION_BUILD_TESTS)
  add_test(NAME MotionLoopback
           COMMAND ${PROJECT_SOURCE_DIR}/tests/service/loopback_test.sh $<TARGET_FILE:motiond> $<TARGET_FILE:motionctl>
                   $<TARGET_FILE:motion-lab> ${PROJECT_SOURCE_DIR}/models)
  set_tests_properties(MotionLoopback PROPERTIES TIMEOUT 600)
endif()
