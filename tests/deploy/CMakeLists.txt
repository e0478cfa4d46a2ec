# Deployment checks: deploy/ and the Dockerfile against promtool, a
# live motiond, a live Prometheus and the server's real flags. Shell and
# Python scripts; they need Debian's prometheus, curl and python3-yaml
# (scripts/install-deps.sh) and fail, not skip, without them.
set(MOTION_DEPLOY_TESTS ${CMAKE_CURRENT_SOURCE_DIR})
set(MOTION_DEPLOY_DIR ${PROJECT_SOURCE_DIR}/deploy)
set(MOTION_MODELS_DIR ${PROJECT_SOURCE_DIR}/models)

add_test(NAME DeployPromtoolRules COMMAND ${MOTION_DEPLOY_TESTS}/promtool_check.sh ${MOTION_DEPLOY_DIR})
add_test(NAME DeployMotiondMetrics
         COMMAND ${MOTION_DEPLOY_TESTS}/motiond_metrics.sh $<TARGET_FILE:motiond> $<TARGET_FILE:motionctl>
                 ${MOTION_MODELS_DIR} ${MOTION_DEPLOY_DIR})
add_test(NAME DeployPrometheusScrape
         COMMAND ${MOTION_DEPLOY_TESTS}/prometheus_scrape.sh $<TARGET_FILE:motiond> $<TARGET_FILE:motionctl>
                 ${MOTION_MODELS_DIR} ${MOTION_DEPLOY_DIR})
add_test(NAME DeployModelUpgrade
         COMMAND ${MOTION_DEPLOY_TESTS}/model_upgrade.sh $<TARGET_FILE:motiond> $<TARGET_FILE:motionctl>
                 ${MOTION_MODELS_DIR})
add_test(NAME DeployManifests
         COMMAND ${MOTION_DEPLOY_TESTS}/manifests_check.py $<TARGET_FILE:motiond> $<TARGET_FILE:motionctl>
                 ${PROJECT_SOURCE_DIR})
add_test(NAME DeployDockerfileLibs
         COMMAND ${MOTION_DEPLOY_TESTS}/dockerfile_libs.sh ${PROJECT_SOURCE_DIR}/Dockerfile $<TARGET_FILE:motiond> --
                 $<TARGET_FILE:motionctl> $<TARGET_FILE:motion-lab>)
# Each takes well under a minute; the margin is for ASan builds on a loaded machine.
# The scripts stop themselves (and their servers) after 110 s.
set_tests_properties(DeployPromtoolRules DeployMotiondMetrics DeployPrometheusScrape DeployModelUpgrade
                     DeployManifests DeployDockerfileLibs PROPERTIES TIMEOUT 150 LABELS deploy)

# SIGKILL during Train-publish and motion-lab publish (12 rounds each: every fault point of
# core/io/fault_point.h once, and 4 kills at random moments), and a reload loop under Generate load for 20 s.
# The 30-round runs of docs/reliability.md are the same scripts with --rounds 30.
add_test(NAME FaultPublishKillTrain COMMAND ${PROJECT_SOURCE_DIR}/scripts/fault-publish-kill.sh --mode train --rounds 12
                                            --build ${CMAKE_BINARY_DIR})
add_test(NAME FaultPublishKillLab COMMAND ${PROJECT_SOURCE_DIR}/scripts/fault-publish-kill.sh --mode lab --rounds 12
                                          --build ${CMAKE_BINARY_DIR})
add_test(NAME FaultReloadUnderLoad COMMAND ${PROJECT_SOURCE_DIR}/scripts/fault-reload-under-load.sh --duration 20
                                           --build ${CMAKE_BINARY_DIR})
# The scripts stop themselves (and their servers) before the timeout: watchdog in tests/deploy/lib.sh.
set_tests_properties(FaultPublishKillTrain FaultPublishKillLab FaultReloadUnderLoad PROPERTIES TIMEOUT 900 LABELS fault
                     RUN_SERIAL TRUE)
