# motionctl: the command-line client of motiond.
add_executable(motionctl motionctl.cpp)
target_link_libraries(motionctl PRIVATE motion_core motion_proto gRPC::grpc++ CLI11::CLI11
                                        nlohmann_json::nlohmann_json)
