# motion_server: the gRPC service on the engine (proto -> server -> core);
# motiond: its executable.
add_library(motion_server STATIC classify_stream.cpp client_text.cpp convert.cpp generator_backend.cpp http_endpoint.cpp json_log_format.cpp metrics.cpp
                                 model_registry.cpp request_cost.cpp request_queue.cpp scene_placement.cpp text_log_format.cpp
                                 motion_service.cpp server.cpp stream_registry.cpp train_job.cpp
                                 generator_train_job.cpp trial_classification.cpp)
target_include_directories(motion_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_server PUBLIC motion_core motion_proto gRPC::grpc++ gRPC::grpc++_reflection
                                           prometheus-cpp::core PkgConfig::HTTPLIB spdlog::spdlog
                                    PRIVATE nlohmann_json::nlohmann_json)

add_executable(motiond main.cpp)
target_link_libraries(motiond PRIVATE motion_server CLI11::CLI11)

motion_add_test(motion_server_tests server_test.cpp classify_stream_test.cpp stream_registry_test.cpp json_log_format_test.cpp model_registry_test.cpp request_queue_test.cpp http_endpoint_test.cpp
                client_text_test.cpp request_cost_test.cpp text_log_format_test.cpp hardening_test.cpp
                generator_train_job_test.cpp scene_placement_test.cpp)
if(TARGET motion_server_tests)
  target_link_libraries(motion_server_tests PRIVATE motion_server)
endif()
