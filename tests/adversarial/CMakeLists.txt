# A hostile client against a live motiond (scripts/adversarial.sh runs it; ctest AdversarialLoopback).
add_executable(motion-adversary motion_adversary.cpp)
target_link_libraries(motion-adversary PRIVATE motion_server motion_test_support CLI11::CLI11)
add_test(NAME AdversarialLoopback COMMAND ${PROJECT_SOURCE_DIR}/scripts/adversarial.sh --build ${CMAKE_BINARY_DIR})
# About 3 minutes (4 cancelled Train jobs are most of it); the script stops itself after 400 s.
set_tests_properties(AdversarialLoopback PROPERTIES TIMEOUT 480 LABELS adversarial RUN_SERIAL TRUE)
