# Exchange with animation software (issue 18): the exported BVH and glTF
# binary files imported by a real importer, Blender (headless; Debian's
# blender from scripts/install-deps.sh; the test fails without it).
add_executable(motion_export_fixture export_fixture.cpp)
target_link_libraries(motion_export_fixture PRIVATE motion_export motion_test_support nlohmann_json::nlohmann_json)

add_test(NAME BlenderImport COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blender_import.sh $<TARGET_FILE:motion-lab>
                                    $<TARGET_FILE:motion_export_fixture> ${PROJECT_SOURCE_DIR}/models/generator-cond)
set_tests_properties(BlenderImport PROPERTIES TIMEOUT 150 LABELS exchange)
