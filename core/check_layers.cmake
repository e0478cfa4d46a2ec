# The include rule of core/'s layers (core/CMakeLists.txt, motion_add_layer):
# a header or source of a layer may include "core/<folder>/..." only when the
# folder belongs to the layer itself or to a layer below it (its DEPS and
# theirs). Test files (*_test.cpp, *test_support*) are left out: the tests
# are one executable that links every layer. Every folder of core/ holding
# sources must belong to a layer.
#
# core/CMakeLists.txt includes this file, writes the layer table with
# motion_write_layer_table and checks at configure time with
# motion_check_layer_includes. The build and ctest (CoreLayerIncludes) run it
# as a script on the written table:
#   cmake -DMOTION_SOURCE_DIR=<checkout> -DMOTION_LAYER_TABLE=<build>/core/core_layers.cmake -P core/check_layers.cmake
# A violation is a fatal error naming the file, the include and the rule.

if(CMAKE_SCRIPT_MODE_FILE)
  cmake_minimum_required(VERSION 3.25)
endif()

# The layers declared so far, as a CMake script that sets the same variables.
function(motion_write_layer_table path)
  set(text "# Written by core/CMakeLists.txt: the layers of core/ and what each may include.\n")
  string(APPEND text "set(MOTION_CORE_LAYERS \"${MOTION_CORE_LAYERS}\")\n")
  foreach(layer IN LISTS MOTION_CORE_LAYERS)
    string(APPEND text "set(MOTION_LAYER_${layer}_FOLDERS \"${MOTION_LAYER_${layer}_FOLDERS}\")\n")
    string(APPEND text "set(MOTION_LAYER_${layer}_ALLOWED \"${MOTION_LAYER_${layer}_ALLOWED}\")\n")
  endforeach()
  file(CONFIGURE OUTPUT ${path} CONTENT "${text}" @ONLY)
endfunction()

# Fails (FATAL_ERROR) with every violation under source_dir/core.
function(motion_check_layer_includes source_dir)
  foreach(layer IN LISTS MOTION_CORE_LAYERS)
    foreach(folder IN LISTS MOTION_LAYER_${layer}_FOLDERS)
      set(layer_of_${folder} ${layer})
    endforeach()
  endforeach()

  file(GLOB_RECURSE files RELATIVE ${source_dir} ${source_dir}/core/*.h ${source_dir}/core/*.cpp)
  list(SORT files)
  set(problems "")
  foreach(file IN LISTS files)
    get_filename_component(dir ${file} DIRECTORY)
    string(REGEX REPLACE "^core/" "" folder ${dir})
    if(NOT DEFINED layer_of_${folder})
      list(APPEND problems "${file}: folder core/${folder}/ belongs to no layer (motion_add_layer in core/CMakeLists.txt)")
      continue()
    endif()
    if(file MATCHES "_test\\.cpp$" OR file MATCHES "test_support")
      continue()
    endif()
    set(layer ${layer_of_${folder}})
    file(STRINGS ${source_dir}/${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"core/")
    foreach(line IN LISTS includes)
      if(NOT line MATCHES "\"core/(.+)/[^/\"]+\"")
        continue()
      endif()
      set(target_folder ${CMAKE_MATCH_1})
      string(STRIP "${line}" line)
      if(NOT DEFINED layer_of_${target_folder})
        list(APPEND problems "${file}: ${line}: core/${target_folder}/ belongs to no layer")
      elseif(NOT layer_of_${target_folder} IN_LIST MOTION_LAYER_${layer}_ALLOWED)
        string(REPLACE ";" " " allowed "${MOTION_LAYER_${layer}_ALLOWED}")
        list(APPEND problems
             "${file}: ${line}: layer ${layer} (core/${folder}/) does not depend on layer ${layer_of_${target_folder}} (core/${target_folder}/), it may include only the layers ${allowed}")
      endif()
    endforeach()
  endforeach()

  if(problems)
    list(LENGTH problems count)
    string(REPLACE ";" "\n  " text "${problems}")
    message(FATAL_ERROR "core/ layer check: ${count} include(s) against the layers (core/CMakeLists.txt, docs/engine.md \"Layers\"):\n  ${text}\n")
  endif()
endfunction()

if(CMAKE_SCRIPT_MODE_FILE STREQUAL CMAKE_CURRENT_LIST_FILE)
  if(NOT DEFINED MOTION_SOURCE_DIR OR NOT DEFINED MOTION_LAYER_TABLE)
    message(FATAL_ERROR "usage: cmake -DMOTION_SOURCE_DIR=<checkout> -DMOTION_LAYER_TABLE=<table> -P check_layers.cmake")
  endif()
  include(${MOTION_LAYER_TABLE})
  motion_check_layer_includes(${MOTION_SOURCE_DIR})
endif()
