# The client libraries in their own languages against a live motiond.
add_test(NAME PythonClient COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_client.sh $<TARGET_FILE:motiond>
                                   $<TARGET_FILE:motionctl> $<TARGET_FILE:motion-lab>)
set_tests_properties(PythonClient PROPERTIES TIMEOUT 360 LABELS clients)
add_test(NAME BrowserPlayground COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/playground.sh $<TARGET_FILE:motiond>
                                        $<TARGET_FILE:motionctl> $<TARGET_FILE:motion-lab>)
set_tests_properties(BrowserPlayground PROPERTIES TIMEOUT 300 LABELS clients)
add_test(NAME BlenderAddon COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blender_addon.sh $<TARGET_FILE:motiond>
                                   $<TARGET_FILE:motionctl>)
set_tests_properties(BlenderAddon PROPERTIES TIMEOUT 360 LABELS clients)
