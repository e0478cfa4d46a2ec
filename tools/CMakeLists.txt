# Small programs linked to the engine: every tools/*.cpp is one executable.
file(GLOB MOTION_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${MOTION_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE motion_core)
endforeach()

# motion-lab: the lab's command line (synthesise, inspect, train, evaluate, ...).
find_package(CLI11 REQUIRED)
file(GLOB MOTION_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motion_lab/*.cpp)
list(FILTER MOTION_LAB_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_executable(motion-lab ${MOTION_LAB_SOURCES})
target_link_libraries(motion-lab PRIVATE motion_core motion_render CLI11::CLI11 nlohmann_json::nlohmann_json)

if(MOTION_BUILD_TESTS)
  add_test(NAME MotionLabSmoke COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/motion_lab_smoke.sh $<TARGET_FILE:motion-lab>)
  set_tests_properties(MotionLabSmoke PROPERTIES TIMEOUT 300)
endif()
