# The engine (tensors, autograd, ops, layers, optimizers, models, I/O), one
# static library per layer. A layer is one folder of core/ (or, for the
# kernel, four folders whose files include each other), and DEPS names the
# layers whose headers its sources include. A layer may only name layers
# declared above it, so the layers form a DAG; core/check_layers.cmake fails
# the configure and the build when a source includes a header of a layer that
# is neither its own nor below it (docs/engine.md, "Layers").
# Sources are picked up by folder; *_test.cpp files beside them form the unit
# tests, one executable for all layers.
include(${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)

# The fuzz build (fuzz/): the harnesses read files, checkpoints and wire
# messages, so it builds the engine without the simulator, which none of them
# links.
set(MOTION_SKIPPED_LAYERS "")
if(MOTION_FUZZ)
  set(MOTION_SKIPPED_LAYERS sim)
endif()

# A sanitized Debug build (the `asan` preset) compiles the numeric code at
# -O2, still instrumented and with assertions on: the engine (tensor storage,
# ops, autograd, layers, optimizers), the simulator and the mocap data layer.
# At -O0 Eigen's products and small fixed-size matrices run one to two orders
# of magnitude slower, and the tests that simulate a corpus and train on it
# take most of an hour.
set(MOTION_KERNEL_O2 OFF)
if(MOTION_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(MOTION_KERNEL_O2 ON)
endif()

set(MOTION_CORE_LAYERS "")

# motion_add_layer(NAME FOLDERS folder... [DEPS layer...]): the static library
# motion_<NAME> from the non-test sources of core/<folder>/ (each folder on its
# own: core/mocap does not take in core/mocap/formats), linking the layers in
# DEPS. Records the folders and the layers the sources may include for
# motion_check_layer_includes.
function(motion_add_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "FOLDERS;DEPS")
  set(allowed ${name})
  foreach(dep IN LISTS ARG_DEPS)
    if(NOT dep IN_LIST MOTION_CORE_LAYERS)
      message(FATAL_ERROR "core layer ${name}: DEPS names ${dep}, which is not a layer declared before it")
    endif()
    list(APPEND allowed ${MOTION_LAYER_${dep}_ALLOWED})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  foreach(folder IN LISTS ARG_FOLDERS)
    set(MOTION_FOLDER_LAYER_${folder} ${name} PARENT_SCOPE)
  endforeach()
  set(MOTION_LAYER_${name}_FOLDERS ${ARG_FOLDERS} PARENT_SCOPE)
  set(MOTION_LAYER_${name}_ALLOWED ${allowed} PARENT_SCOPE)
  set(MOTION_CORE_LAYERS ${MOTION_CORE_LAYERS} ${name} PARENT_SCOPE)
  if(name IN_LIST MOTION_SKIPPED_LAYERS)
    return()
  endif()

  set(sources "")
  foreach(folder IN LISTS ARG_FOLDERS)
    file(GLOB folder_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
    list(APPEND sources ${folder_sources})
  endforeach()
  list(FILTER sources EXCLUDE REGEX "_test\\.cpp$")
  if(MOTION_KERNEL_O2)
    set(kernel_sources ${sources})
    list(FILTER kernel_sources INCLUDE REGEX "/core/(tensor|ops|autograd|nn|optim|sim|mocap)/")
    set_source_files_properties(${kernel_sources} PROPERTIES COMPILE_OPTIONS -O2)
  endif()

  add_library(motion_${name} STATIC ${sources})
  target_include_directories(motion_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_include_directories(motion_${name} PRIVATE ${OpenBLAS_INCLUDE_DIRS})
  target_link_libraries(motion_${name} PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(motion_${name} PUBLIC EIGEN_DONT_PARALLELIZE)
  foreach(dep IN LISTS ARG_DEPS)
    if(NOT dep IN_LIST MOTION_SKIPPED_LAYERS)
      target_link_libraries(motion_${name} PUBLIC motion_${dep})
    endif()
  endforeach()
endfunction()

# From the bottom up. A layer's DEPS are the layers its sources include
# directly; what those include comes with them.
# The tensor kernel: tensors include the autograd node, autograd's engine
# runs ops, ops record autograd nodes and run on the thread pool, which
# carries the grad mode into its workers.
motion_add_layer(kernel FOLDERS tensor autograd ops parallel)
target_link_libraries(motion_kernel PUBLIC ${OpenBLAS_LIBRARIES})
motion_add_layer(random FOLDERS random)
motion_add_layer(io FOLDERS io DEPS kernel)
motion_add_layer(nn FOLDERS nn DEPS kernel)
motion_add_layer(optim FOLDERS optim DEPS kernel)
# The mocap data layer: the trial model at its root, then marker and point-set
# names, file formats, preprocessing, skeleton fitting and datasets.
motion_add_layer(mocap FOLDERS mocap)
motion_add_layer(mocap_naming FOLDERS mocap/naming DEPS mocap io)
motion_add_layer(mocap_formats FOLDERS mocap/formats DEPS mocap mocap_naming io)
motion_add_layer(mocap_preprocessing FOLDERS mocap/preprocessing DEPS mocap mocap_naming)
motion_add_layer(mocap_skeleton FOLDERS mocap/skeleton DEPS mocap mocap_naming mocap_preprocessing)
motion_add_layer(mocap_dataset FOLDERS mocap/dataset DEPS mocap mocap_naming mocap_formats mocap_preprocessing io random)
# The metrics: of classifications, of feature sets (FID, diversity,
# multimodality) and of the plausibility of motions' marker trajectories, and
# the quantile of a sample.
motion_add_layer(eval FOLDERS eval DEPS random mocap)
motion_add_layer(animation FOLDERS animation DEPS mocap mocap_naming mocap_preprocessing mocap_skeleton io)
motion_add_layer(sim FOLDERS sim DEPS kernel io random mocap mocap_naming mocap_formats mocap_preprocessing
                 mocap_dataset)
motion_add_layer(models FOLDERS models DEPS kernel nn mocap_naming mocap_preprocessing)
# The training loops: the classifier's, and the conditional GAN's on the
# models' generator and critic (with its optimizer state in checkpoints).
motion_add_layer(train FOLDERS train DEPS kernel io random nn optim models)
motion_add_layer(classify FOLDERS classify DEPS kernel io eval train models mocap mocap_naming mocap_preprocessing
                 mocap_dataset sim)
motion_add_layer(generate FOLDERS generate DEPS kernel io random eval nn optim train models mocap mocap_naming
                 mocap_preprocessing mocap_dataset classify)
motion_add_layer(repository FOLDERS repository DEPS io classify generate)

# motion_core: every layer, for server/, client/, tools/, bench/, fuzz/ and the tests.
add_library(motion_core INTERFACE)
foreach(layer IN LISTS MOTION_CORE_LAYERS)
  if(NOT layer IN_LIST MOTION_SKIPPED_LAYERS)
    target_link_libraries(motion_core INTERFACE motion_${layer})
  endif()
endforeach()

# The include rule, checked now (a violation fails the configure) and again
# by the build whenever a file of core/ changes (target motion_core_layers).
set(MOTION_LAYER_TABLE ${CMAKE_CURRENT_BINARY_DIR}/core_layers.cmake)
motion_write_layer_table(${MOTION_LAYER_TABLE})
motion_check_layer_includes(${PROJECT_SOURCE_DIR})
file(GLOB_RECURSE MOTION_CORE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(MOTION_LAYER_CHECK_COMMAND ${CMAKE_COMMAND} -DMOTION_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                               -DMOTION_LAYER_TABLE=${MOTION_LAYER_TABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/core_layers.checked
  COMMAND ${MOTION_LAYER_CHECK_COMMAND}
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/core_layers.checked
  DEPENDS ${MOTION_CORE_FILES} ${MOTION_LAYER_TABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake
  COMMENT "Checking the includes of core/ against its layers"
  VERBATIM)
add_custom_target(motion_core_layers ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/core_layers.checked)

if(MOTION_BUILD_TESTS)
  add_test(NAME CoreLayerIncludes COMMAND ${MOTION_LAYER_CHECK_COMMAND})
  file(GLOB_RECURSE MOTION_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  motion_add_test(motion_core_tests ${MOTION_CORE_TESTS})
endif()
