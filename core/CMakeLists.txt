# motion_core: the engine (tensors, autograd, ops, layers, optimizers, models, I/O).
# Sources are picked up by folder; *_test.cpp files beside them form the unit tests.
file(GLOB_RECURSE MOTION_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER MOTION_CORE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
if(MOTION_FUZZ)
  # The harnesses read files, checkpoints and wire messages (fuzz/): the
  # engine without the simulator, which none of them links.
  list(FILTER MOTION_CORE_SOURCES EXCLUDE REGEX "/core/sim/")
endif()

# A sanitized Debug build (the `asan` preset) compiles the numeric code at
# -O2, still instrumented and with assertions on: the engine (tensor storage,
# ops, autograd, layers, optimizers), the simulator and the mocap data layer.
# At -O0 Eigen's products and small fixed-size matrices run one to two orders
# of magnitude slower, and the tests that simulate a corpus and train on it
# take most of an hour.
if(MOTION_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(MOTION_KERNEL_SOURCES ${MOTION_CORE_SOURCES})
  list(FILTER MOTION_KERNEL_SOURCES INCLUDE REGEX "/core/(tensor|ops|autograd|nn|optim|sim|mocap)/")
  set_source_files_properties(${MOTION_KERNEL_SOURCES} PROPERTIES COMPILE_OPTIONS -O2)
endif()

add_library(motion_core STATIC ${MOTION_CORE_SOURCES})
target_include_directories(motion_core PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(motion_core PRIVATE ${OpenBLAS_INCLUDE_DIRS})
target_link_libraries(motion_core PUBLIC Eigen3::Eigen Threads::Threads ${OpenBLAS_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(motion_core PUBLIC EIGEN_DONT_PARALLELIZE)

if(MOTION_BUILD_TESTS)
  file(GLOB_RECURSE MOTION_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  motion_add_test(motion_core_tests ${MOTION_CORE_TESTS})
endif()
