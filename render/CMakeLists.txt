# motion_render: pictures of motions and results. Stick figures of a
# trial as a PNG filmstrip, SVG or animated GIF; training curves, confusion
# matrices and metric bars as PNG or SVG. Drawing with cairo, GIF encoding
# with giflib. Depends on motion_core (the mocap types); core does not depend
# on it. *_test.cpp files beside the sources form motion_render_tests.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(GIF 5 REQUIRED)  # giflib has no pkg-config file on Debian 12: CMake's FindGIF

file(GLOB MOTION_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER MOTION_RENDER_SOURCES EXCLUDE REGEX "_test\\.cpp$")

add_library(motion_render STATIC ${MOTION_RENDER_SOURCES})
target_include_directories(motion_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_render PUBLIC motion_core PkgConfig::CAIRO PRIVATE GIF::GIF nlohmann_json::nlohmann_json)

if(MOTION_BUILD_TESTS)
  file(GLOB MOTION_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  motion_add_test(motion_render_tests ${MOTION_RENDER_TESTS})
  target_link_libraries(motion_render_tests PRIVATE motion_render GIF::GIF)
  # The bundled models' training logs and docs/results are test inputs.
  target_compile_definitions(motion_render_tests PRIVATE MOTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
