# GoogleTest suites, compiled into one executable (ITK and CGAL templates compile slowly).
set(UnionOfSpheresTests
  itkUnionOfSpheresImageGTest.cxx
  itkUnionOfSpheresBinaryGTest.cxx
  itkUnionOfSpheresSimplifyGTest.cxx
  itkUnionOfSpheresAssignmentGTest.cxx
  itkUnionOfSpheresMatchingGTest.cxx
  itkUnionOfSpheresMorphGTest.cxx
  itkUnionOfSpheresRegistrationGTest.cxx
  itkUnionOfSpheresSlicesGTest.cxx
  itkUnionOfSpheresVolumesGTest.cxx
  itkUnionOfSpheresShapesGTest.cxx
  itkUnionOfSpheresMeshGTest.cxx
  itkUnionOfSpheresStressGTest.cxx
)
set(UnionOfSpheres_TEST_INPUT "${CMAKE_CURRENT_SOURCE_DIR}/Input")

# In an ITK tree or an ITKModuleExternal build, ITK's GoogleTest driver; otherwise the system's.
if(COMMAND itk_module_test)
  itk_module_test()
  creategoogletestdriver(UnionOfSpheres "${UnionOfSpheres-Test_LIBRARIES}" "${UnionOfSpheresTests}")
  set(UnionOfSpheresTestTarget UnionOfSpheresGTestDriver)
  set(UnionOfSpheresTestLibraries ${UnionOfSpheres-Test_LIBRARIES})
else()
  uos_use_itk(${UnionOfSpheres_TEST_ITK_COMPONENTS})
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(UnionOfSpheresGTests ${UnionOfSpheresTests})
  target_link_libraries(UnionOfSpheresGTests PRIVATE UnionOfSpheres GTest::gtest_main ${ITK_LIBRARIES})
  gtest_discover_tests(UnionOfSpheresGTests DISCOVERY_TIMEOUT 60)
  set(UnionOfSpheresTestTarget UnionOfSpheresGTests)
  set(UnionOfSpheresTestLibraries UnionOfSpheres ${ITK_LIBRARIES})
endif()
target_compile_definitions(${UnionOfSpheresTestTarget} PRIVATE UnionOfSpheres_TEST_INPUT="${UnionOfSpheres_TEST_INPUT}")

# The README's C++ snippets compile (not twice: the sanitizer build skips them).
if(NOT UnionOfSpheres_SANITIZE)
  include(ReadmeSnippets.cmake)
endif()

# The installed package taken as a user's project takes it: with ITK found before and after the
# module, and as the README's CMake snippet says; and the installed uos runs away from the source
# tree. Not in a sanitizer build (the consumers are compiled without the sanitizers), nor where
# the module is built as one of ITK's (there is no package of its own to install).
if(NOT UnionOfSpheres_SANITIZE AND NOT COMMAND itk_module_test)
  add_test(NAME UnionOfSpheresPackage.ConsumerProjectsBuildAndRun
    COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/Consumer
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/consumer -DIMAGE=${UnionOfSpheres_TEST_INPUT}/ShapeCircle.png
      -DREADME=${UnionOfSpheres_SOURCE_DIR}/README.md
      $<$<TARGET_EXISTS:uos>:-DVOLUME=${UnionOfSpheres_TEST_INPUT}/KmeansTest_T1UCharRaw.nii.gz>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckConsumer.cmake)
  set_tests_properties(UnionOfSpheresPackage.ConsumerProjectsBuildAndRun PROPERTIES TIMEOUT 900)
endif()

# The Python wrapping cannot be built against Debian's ITK; instead every class and type that
# wrapping/*.wrap names is compiled as an explicit instantiation (WrappingInstantiations.cmake),
# and three wrong .wrap files must fail to compile, with the compiler naming what is wrong.
option(UnionOfSpheres_CHECK_WRAPPING "Compile the explicit instantiations the .wrap files name" ON)
if(UnionOfSpheres_CHECK_WRAPPING)
  include(WrappingInstantiations.cmake)
  file(GLOB UnionOfSpheres_WRAP_FILES CONFIGURE_DEPENDS ${UnionOfSpheres_SOURCE_DIR}/wrapping/*.wrap)
  set(UnionOfSpheres_WRAP_INSTANTIATIONS "")
  foreach(wrap ${UnionOfSpheres_WRAP_FILES})
    get_filename_component(name ${wrap} NAME_WE)
    uos_wrap_instantiations(${wrap} ${CMAKE_CURRENT_BINARY_DIR}/wrapping/${name}Instantiations.cxx)
    list(APPEND UnionOfSpheres_WRAP_INSTANTIATIONS ${CMAKE_CURRENT_BINARY_DIR}/wrapping/${name}Instantiations.cxx)
  endforeach()
  add_library(UnionOfSpheresWrappingCheck OBJECT ${UnionOfSpheres_WRAP_INSTANTIATIONS})
  target_link_libraries(UnionOfSpheresWrappingCheck PRIVATE ${UnionOfSpheresTestLibraries})

  # A wrong .wrap file must fail to build, for the stated reason.
  function(uos_wrapping_must_fail name reason)
    uos_wrap_instantiations(${CMAKE_CURRENT_SOURCE_DIR}/Input/wrapping/${name}.wrap
      ${CMAKE_CURRENT_BINARY_DIR}/wrapping/${name}Instantiations.cxx)
    add_library(UnionOfSpheresWrappingCheck${name} OBJECT EXCLUDE_FROM_ALL
      ${CMAKE_CURRENT_BINARY_DIR}/wrapping/${name}Instantiations.cxx)
    target_link_libraries(UnionOfSpheresWrappingCheck${name} PRIVATE ${UnionOfSpheresTestLibraries})
    add_test(NAME UnionOfSpheresWrapping.${name}IsRefused
      COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target UnionOfSpheresWrappingCheck${name})
    set_tests_properties(UnionOfSpheresWrapping.${name}IsRefused PROPERTIES PASS_REGULAR_EXPRESSION "${reason}")
  endfunction()
  uos_wrapping_must_fail(NoSuchClass "itkUnionOfSpheresNoSuchFilter.h: No such file")
  uos_wrapping_must_fail(WrongType "ImageToUnionOfSpheresFilter takes 2D images")
  uos_wrapping_must_fail(NoSuchStruct "SphereMatchingOptions.* is not a member of")
endif()
