# uos, the command line: one program with a subcommand per job.
add_executable(uos
  uos.cxx
  uosCommon.cxx
  uosSpheres.cxx
  uosMatch.cxx
  uosBench.cxx
  uosMorph.cxx
  uosRegister.cxx
  uosSlices.cxx
  uosShapes.cxx
  uosVolumes.cxx
)
target_link_libraries(uos PRIVATE UnionOfSpheres ${ITK_LIBRARIES})
target_compile_definitions(uos PRIVATE UnionOfSpheres_DATA_DIR="${PROJECT_SOURCE_DIR}/test/Input")
install(TARGETS uos RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The command line's refusals of bad input: a clear message, nothing written.
if(BUILD_TESTING)
  add_test(NAME uos.slices.FactorZeroIsRefused
    COMMAND uos slices ${PROJECT_SOURCE_DIR}/test/Input/KmeansTest_T1UCharRaw.nii.gz uos-refused.nii.gz --factor 0)
  add_test(NAME uos.slices.TwoDimensionalImageIsRefused
    COMMAND uos slices ${PROJECT_SOURCE_DIR}/test/Input/FatMRISlice.png uos-refused.nii.gz --factor 2)
  add_test(NAME uos.shapes.SpheresFramesAreUnionsOfSpheres
    COMMAND ${CMAKE_COMMAND} -DUOS=$<TARGET_FILE:uos> -DA=${PROJECT_SOURCE_DIR}/test/Input/ShapeC.png
      -DB=${PROJECT_SOURCE_DIR}/test/Input/ShapeCircle.png -DOUT=${CMAKE_CURRENT_BINARY_DIR}/uos-sphere-frames
      -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckSphereFrames.cmake)
  add_test(NAME uos.mirror.ConstantImageIsRefused
    COMMAND uos mirror ${PROJECT_SOURCE_DIR}/test/Input/Constant32x32.mha)
  set_tests_properties(uos.mirror.ConstantImageIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "uos mirror: the image is constant \\(7.000000\\): every line through it is a symmetry line")
  add_test(NAME uos.register.OutlierFactorBelowOneIsRefused
    COMMAND uos register ${PROJECT_SOURCE_DIR}/test/Input/RatLungSlice1.mha
      ${PROJECT_SOURCE_DIR}/test/Input/RatLungSlice2.mha --outlier-factor 0.5)
  set_tests_properties(uos.register.OutlierFactorBelowOneIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "RegisterSpheres: bad options .*outlier factor 0 or >= 1")
  set_tests_properties(uos.slices.FactorZeroIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "--factor takes a whole number, at least 1")
  set_tests_properties(uos.slices.TwoDimensionalImageIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "is a 2D image \\(one slice\\); slice interpolation needs a volume")
endif()
