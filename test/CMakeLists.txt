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
  # The volume and DICOM series I/O of uos slices, tested here.
  ${PROJECT_SOURCE_DIR}/examples/uosVolumes.cxx
)
set(UnionOfSpheres_TEST_INPUT "${CMAKE_CURRENT_SOURCE_DIR}/Input")

if(COMMAND itk_module_test)
  itk_module_test()
  creategoogletestdriver(UnionOfSpheres "${UnionOfSpheres-Test_LIBRARIES}" "${UnionOfSpheresTests}")
  target_compile_definitions(UnionOfSpheresGTestDriver PRIVATE
    UnionOfSpheres_TEST_INPUT="${UnionOfSpheres_TEST_INPUT}")
  target_include_directories(UnionOfSpheresGTestDriver PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(UnionOfSpheresGTests ${UnionOfSpheresTests})
target_link_libraries(UnionOfSpheresGTests PRIVATE UnionOfSpheres GTest::gtest_main ${ITK_LIBRARIES})
target_compile_definitions(UnionOfSpheresGTests PRIVATE UnionOfSpheres_TEST_INPUT="${UnionOfSpheres_TEST_INPUT}")
target_include_directories(UnionOfSpheresGTests PRIVATE ${PROJECT_SOURCE_DIR}/examples)
gtest_discover_tests(UnionOfSpheresGTests DISCOVERY_TIMEOUT 60)
