# Shared test helpers: golden-file loading, finite-difference gradient checks.
file(GLOB MOTION_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(motion_test_support STATIC ${MOTION_TEST_SUPPORT_SOURCES})
target_include_directories(motion_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_test_support PUBLIC motion_core nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(motion_test_support PRIVATE MOTION_DEFAULT_SHARED_DIR="${MOTION_SHARED_DIR}")

# Golden tests: the engine against tensors computed by PyTorch (../shared/golden).
file(GLOB MOTION_GOLDEN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*_test.cpp)
motion_add_test(motion_golden_tests ${MOTION_GOLDEN_TESTS})

# Deployment checks: deploy/, the Dockerfile, a live motiond and Prometheus.
add_subdirectory(deploy)

# Exchange with animation software: exported files opened in Blender.
add_subdirectory(exchange)

# Scripts that compute reported figures, on fixed inputs.
add_subdirectory(scripts)
