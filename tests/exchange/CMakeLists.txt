# Exchange with animation software: the character animations motion-lab
# writes, imported by a real importer, Blender (headless; Debian's blender
# from scripts/install-deps.sh; the test fails without it).
# The character animation (core/animation/): `motion-lab convert` of a
# simulated trial and of two generated motions as BVH and glb at 60 fps for a
# 1.80 m character, imported by Blender (character_import_check.py), and every
# glb through the Khronos glTF validator (tests/gltf_validator, npm ci).
add_executable(motion_character_fixture character_fixture.cpp)
target_link_libraries(motion_character_fixture PRIVATE motion_core motion_test_support nlohmann_json::nlohmann_json)

add_test(NAME CharacterExchange COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/character_exchange.sh $<TARGET_FILE:motion-lab>
                                        $<TARGET_FILE:motion_character_fixture> ${PROJECT_SOURCE_DIR}/models/generator-cond)
set_tests_properties(CharacterExchange PROPERTIES TIMEOUT 240 LABELS exchange)
