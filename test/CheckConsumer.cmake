# Installs the built module into OUT/prefix, then configures, builds and runs user projects
# against it: the one in SOURCE with ITK found before and after the module, and, given README,
# the README's CMake snippet as a project around SOURCE/consumer.cxx. Each must read IMAGE and
# build its union. Given VOLUME, the installed uos must upsample a copy of it from OUT, with no
# path of the source tree in the program.
foreach(variable BUILD SOURCE OUT IMAGE)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "CheckConsumer.cmake needs -D${variable}=...")
  endif()
endforeach()
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${OUT}/prefix
  RESULT_VARIABLE result OUTPUT_QUIET ERROR_VARIABLE errors)
if(result)
  message(FATAL_ERROR "installing the module failed: ${errors}")
endif()

# Configures, builds and runs the project in `source` (its program `program`), as `label`.
function(check_project label source program)
  set(build ${OUT}/build-${label})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${source} -B ${build} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${OUT}/prefix ${ARGN}
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(result)
    message(FATAL_ERROR "configuring ${label} failed:\n${output}\n${errors}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${build}
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(result)
    message(FATAL_ERROR "building ${label} failed:\n${output}\n${errors}")
  endif()
  execute_process(COMMAND ${build}/${program} ${IMAGE} RESULT_VARIABLE result OUTPUT_VARIABLE output
    ERROR_VARIABLE errors)
  if(result OR NOT output MATCHES "spheres: [1-9]")
    message(FATAL_ERROR "${label} did not build a union: ${output}${errors}")
  endif()
  message(STATUS "${label}: ${output}")
endfunction()

check_project(itk-first ${SOURCE} consumer -DITK_FIRST=ON)
check_project(itk-after ${SOURCE} consumer -DITK_FIRST=OFF)

if(DEFINED README)
  include(${CMAKE_CURRENT_LIST_DIR}/ReadmeBlocks.cmake)
  file(READ ${README} readme)
  readme_next_block("${readme}" cmake "cmake_minimum_required" found snippet before after)
  if(NOT found)
    message(FATAL_ERROR "${README} has no CMake snippet of a whole project")
  endif()
  file(WRITE ${OUT}/readme-project/CMakeLists.txt "${snippet}")
  configure_file(${SOURCE}/consumer.cxx ${OUT}/readme-project/myTool.cxx COPYONLY)
  check_project(readme-snippet ${OUT}/readme-project myTool)
endif()

if(DEFINED VOLUME)
  set(uos ${OUT}/prefix/bin/uos)
  get_filename_component(dataDirectory ${VOLUME} DIRECTORY)
  string(REGEX REPLACE "([][+.*()^$?|\\\\])" "\\\\\\1" dataPattern "${dataDirectory}")
  file(STRINGS ${uos} sourcePaths REGEX "${dataPattern}")
  if(sourcePaths)
    message(FATAL_ERROR "the installed uos holds a path of the source tree: ${sourcePaths}")
  endif()
  get_filename_component(volumeName ${VOLUME} NAME)
  file(COPY ${VOLUME} DESTINATION ${OUT}/run)
  execute_process(COMMAND ${uos} slices ${volumeName} upsampled.nii.gz --factor 2 WORKING_DIRECTORY ${OUT}/run
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(result OR NOT EXISTS ${OUT}/run/upsampled.nii.gz)
    message(FATAL_ERROR "the installed uos slices failed: ${output}${errors}")
  endif()
  message(STATUS "installed uos slices: ${output}")
endif()
