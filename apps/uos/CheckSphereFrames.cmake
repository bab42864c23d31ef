# uos shapes --spheres: runs it on the C and the disc (3 frames) and checks that each frame is a
# VTK union of spheres of about --target spheres, with its radius array.
# cmake -DUOS=... -DA=... -DB=... -DOUT=... -P CheckSphereFrames.cmake
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${UOS}" shapes "${A}" "${B}" "${OUT}/frame%02d.vtk" --frames 3 --spheres --target 300
  RESULT_VARIABLE result ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "uos shapes --spheres failed (${result}): ${errors}")
endif()
foreach(frame 00 01 02)
  set(file "${OUT}/frame${frame}.vtk")
  file(STRINGS "${file}" points REGEX "^POINTS [0-9]+ ")
  file(STRINGS "${file}" radius REGEX "radius")
  string(REGEX MATCH "[0-9]+" count "${points}")
  # The simplifier aims at the target to within a few percent.
  if(NOT count OR count LESS 250 OR count GREATER 350 OR NOT radius)
    message(FATAL_ERROR "${file}: '${points}' and '${radius}', not a union of about 300 spheres with radii")
  endif()
  message(STATUS "${file}: ${count} spheres")
endforeach()
