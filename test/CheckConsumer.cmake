# Installs the built module into OUT/prefix, then configures, builds and runs the project in
# SOURCE against it, with ITK found before and after the module; each must read IMAGE and build
# its union.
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
foreach(itkFirst ON OFF)
  set(build ${OUT}/build-itk-first-${itkFirst})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${build} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${OUT}/prefix -DITK_FIRST=${itkFirst}
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(result)
    message(FATAL_ERROR "configuring the consumer (ITK_FIRST=${itkFirst}) failed:\n${output}\n${errors}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${build}
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(result)
    message(FATAL_ERROR "building the consumer (ITK_FIRST=${itkFirst}) failed:\n${output}\n${errors}")
  endif()
  execute_process(COMMAND ${build}/consumer ${IMAGE} RESULT_VARIABLE result OUTPUT_VARIABLE output
    ERROR_VARIABLE errors)
  if(result OR NOT output MATCHES "spheres: [1-9]")
    message(FATAL_ERROR "the consumer (ITK_FIRST=${itkFirst}) did not build a union: ${output}${errors}")
  endif()
  message(STATUS "ITK_FIRST=${itkFirst}: ${output}")
endforeach()
