# motionctl: the command-line client of motiond, one file per command.
# motion_load_test: the load generator of `motionctl bench` (no gRPC in it).
add_library(motion_load_test STATIC load_test.cpp)
target_include_directories(motion_load_test PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_load_test PUBLIC Threads::Threads)

motion_add_test(motion_load_test_tests load_test_test.cpp)
if(TARGET motion_load_test_tests)
  target_link_libraries(motion_load_test_tests PRIVATE motion_load_test)
endif()

# Everything of motionctl but main, so the tests link it.
add_library(motion_client STATIC
  connection.cpp exit_codes.cpp wire_sequence.cpp model_version_flags.cpp point_set_flag.cpp model_listing.cpp
  train_progress.cpp
  classify_command.cpp generate_command.cpp train_command.cpp models_command.cpp health_command.cpp
  bench_command.cpp server_phases.cpp watch_command.cpp)
target_include_directories(motion_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_client PUBLIC motion_load_test motion_core motion_proto
                                           gRPC::grpc++ CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::HTTPLIB
                                    PRIVATE simdjson::simdjson)

# generate --render: drawn with render/ (cairo, giflib, their X11 and font libraries), or, with
# MOTION_CLIENT_RENDER=OFF, refused, so that motionctl loads none of those (the server image's motionctl;
# the motion-tools image has the drawing one: Dockerfile).
add_library(motion_picture STATIC motion_picture.cpp)
target_link_libraries(motion_picture PUBLIC motion_core motion_render)
add_library(motion_picture_none STATIC motion_picture_none.cpp)
target_link_libraries(motion_picture_none PUBLIC motion_core)

add_executable(motionctl motionctl.cpp)
target_link_libraries(motionctl PRIVATE absl::synchronization)
if(MOTION_CLIENT_RENDER)
  target_link_libraries(motionctl PRIVATE motion_client motion_picture)
else()
  target_link_libraries(motionctl PRIVATE motion_client motion_picture_none)
endif()

motion_add_test(motion_client_tests connection_test.cpp exit_codes_test.cpp wire_sequence_test.cpp
                model_listing_test.cpp train_progress_test.cpp server_phases_test.cpp)
if(TARGET motion_client_tests)
  target_link_libraries(motion_client_tests PRIVATE motion_client)
endif()

# The real binaries over loopback (tests/service/loopback_test.sh).
if(MOTION_BUILD_TESTS)
  add_test(NAME MotionLoopback
           COMMAND ${PROJECT_SOURCE_DIR}/tests/service/loopback_test.sh $<TARGET_FILE:motiond> $<TARGET_FILE:motionctl>
                   $<TARGET_FILE:motion-lab> ${PROJECT_SOURCE_DIR}/models)
  set_tests_properties(MotionLoopback PROPERTIES TIMEOUT 600)
endif()
