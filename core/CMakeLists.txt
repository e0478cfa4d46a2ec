# motion_core: the engine (tensors, autograd, ops, layers, optimizers, models, I/O).
# Sources are picked up by folder; *_test.cpp files beside them form the unit tests.
file(GLOB_RECURSE MOTION_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER MOTION_CORE_SOURCES EXCLUDE REGEX "_test\\.cpp$")

add_library(motion_core STATIC ${MOTION_CORE_SOURCES})
target_include_directories(motion_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(motion_core PUBLIC EIGEN_DONT_PARALLELIZE)

if(MOTION_BUILD_TESTS)
  file(GLOB_RECURSE MOTION_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  motion_add_test(motion_core_tests ${MOTION_CORE_TESTS})
endif()
