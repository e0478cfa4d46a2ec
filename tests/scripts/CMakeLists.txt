# The Python scripts under scripts/ that turn evaluations into figures, on
# small fixed inputs with known answers.
add_test(NAME GeneratorTargetsScript COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/generator_targets_test.py)
set_tests_properties(GeneratorTargetsScript PROPERTIES TIMEOUT 60 LABELS scripts)
add_test(NAME ReleaseEvalRefusals COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/release_eval_refusals.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ReleaseEvalRefusals PROPERTIES TIMEOUT 60 LABELS scripts)
