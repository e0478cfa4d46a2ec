# motion_server: the gRPC service on the engine (proto -> server -> core);
# motiond: its executable.
add_library(motion_server STATIC capture_file.cpp classify_stream.cpp client_text.cpp convert.cpp generator_backend.cpp http_endpoint.cpp http_gateway.cpp json_log_format.cpp openapi_document.cpp proto_json.cpp metrics.cpp
                                 model_registry.cpp request_cost.cpp request_queue.cpp scene_placement.cpp text_log_format.cpp
                                 generate_request.cpp generated_animation.cpp
                                 motion_service.cpp server.cpp stream_registry.cpp train_job.cpp
                                 generator_train_job.cpp trial_classification.cpp classify_batch.cpp)
target_include_directories(motion_server PUBLIC ${PROJECT_SOURCE_DIR})

# The browser playground (clients/playground), assembled into motiond when three.js is installed there.
set(MOTION_PLAYGROUND_DIR ${PROJECT_SOURCE_DIR}/clients/playground)
set(MOTION_THREE_DIR ${MOTION_PLAYGROUND_DIR}/node_modules/three)
if(EXISTS ${MOTION_THREE_DIR}/build/three.module.min.js)
  set(playground_files
      "/=text/html=${MOTION_PLAYGROUND_DIR}/index.html"
      "/static/playground.js=text/javascript=${MOTION_PLAYGROUND_DIR}/playground.js"
      "/static/vicon_csv.js=text/javascript=${MOTION_PLAYGROUND_DIR}/vicon_csv.js"
      "/static/three.module.min.js=text/javascript=${MOTION_THREE_DIR}/build/three.module.min.js"
      "/static/jsm/controls/OrbitControls.js=text/javascript=${MOTION_THREE_DIR}/examples/jsm/controls/OrbitControls.js"
      "/static/jsm/loaders/GLTFLoader.js=text/javascript=${MOTION_THREE_DIR}/examples/jsm/loaders/GLTFLoader.js"
      "/static/jsm/utils/BufferGeometryUtils.js=text/javascript=${MOTION_THREE_DIR}/examples/jsm/utils/BufferGeometryUtils.js")
  set(playground_deps "")
  foreach(entry IN LISTS playground_files)
    string(REGEX REPLACE "^.*=" "" file "${entry}")
    list(APPEND playground_deps ${file})
  endforeach()
  list(JOIN playground_files "|" playground_arg)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/playground_assets.cpp
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/playground_assets.cpp "-DASSETS=${playground_arg}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/playground_assets.cmake
    DEPENDS ${playground_deps} ${CMAKE_CURRENT_SOURCE_DIR}/playground_assets.cmake
    COMMENT "Assembling the playground into motiond"
    VERBATIM)
  target_sources(motion_server PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/playground_assets.cpp)
  message(STATUS "playground: served at / with the HTTP/JSON API (three.js from ${MOTION_THREE_DIR})")
else()
  target_sources(motion_server PRIVATE playground_assets_none.cpp)
  message(STATUS "playground: not built (no ${MOTION_THREE_DIR}; npm ci in clients/playground)")
endif()
target_link_libraries(motion_server PUBLIC motion_core motion_proto gRPC::grpc++ gRPC::grpc++_reflection
                                           prometheus-cpp::core PkgConfig::HTTPLIB spdlog::spdlog
                                    PRIVATE nlohmann_json::nlohmann_json)

add_executable(motiond main.cpp)
target_link_libraries(motiond PRIVATE motion_server CLI11::CLI11 absl::synchronization)

motion_add_test(motion_server_tests server_test.cpp capture_file_test.cpp classify_stream_test.cpp stream_registry_test.cpp json_log_format_test.cpp model_registry_test.cpp request_queue_test.cpp http_endpoint_test.cpp http_gateway_test.cpp proto_json_test.cpp
                client_text_test.cpp request_cost_test.cpp text_log_format_test.cpp hardening_test.cpp
                generator_train_job_test.cpp generate_animation_test.cpp scene_placement_test.cpp
                dynamic_batcher_test.cpp generate_batching_test.cpp classify_batching_test.cpp metric_children_test.cpp)
if(TARGET motion_server_tests)
  target_link_libraries(motion_server_tests PRIVATE motion_server)
endif()
