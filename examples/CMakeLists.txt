# Short programs an ITK user copies from, built the way ITKModuleTemplate builds its examples: in an
# ITK tree or an ITKModuleExternal build ITK finds the module as one of its own; in the plain
# standalone build the library is a target of this project, and ITK is found with the IO the
# examples read and write (uos_use_itk, the top-level CMakeLists.txt).
cmake_minimum_required(VERSION 3.16.3)
project(UnionOfSpheresExamples)

set(UnionOfSpheresExamples_ITK_COMPONENTS ITKIOImageBase ITKIOMeta ITKIONIFTI ITKIOPNG ITKImageGrid)
if(COMMAND uos_use_itk)
  uos_use_itk(${UnionOfSpheresExamples_ITK_COMPONENTS})
else()
  find_package(ITK REQUIRED COMPONENTS UnionOfSpheres ${UnionOfSpheresExamples_ITK_COMPONENTS})
  include(${ITK_USE_FILE})
endif()

set(UnionOfSpheres_EXAMPLES
  UnionOfSpheresSliceInterpolationExample
  UnionOfSpheresImageRegistrationExample
  UnionOfSpheresMorphExample
)
foreach(example ${UnionOfSpheres_EXAMPLES})
  add_executable(${example} ${example}.cxx)
  target_link_libraries(${example} ${ITK_LIBRARIES} $<$<TARGET_EXISTS:UnionOfSpheres>:UnionOfSpheres>)
endforeach()

# Each example on bundled data, its figures checked.
if(BUILD_TESTING AND DEFINED UnionOfSpheres_SOURCE_DIR)
  set(in ${UnionOfSpheres_SOURCE_DIR}/test/Input)
  add_test(NAME UnionOfSpheresExamples.SliceInterpolation
    COMMAND UnionOfSpheresSliceInterpolationExample ${in}/KmeansTest_T1UCharRaw.nii.gz
      ${CMAKE_CURRENT_BINARY_DIR}/T1-upsampled.nii.gz 2)
  set_tests_properties(UnionOfSpheresExamples.SliceInterpolation PROPERTIES
    PASS_REGULAR_EXPRESSION "^slices 62 -> 184, spacing 1\n$")
  # ITK's fixed slice and its copy turned by about 10 degrees about the image centre.
  add_test(NAME UnionOfSpheresExamples.ImageRegistration
    COMMAND UnionOfSpheresImageRegistrationExample ${in}/BrainProtonDensitySliceBorder20.png
      ${in}/BrainProtonDensitySliceRotated10.png ${CMAKE_CURRENT_BINARY_DIR}/rotated10-resampled.png)
  set_tests_properties(UnionOfSpheresExamples.ImageRegistration PROPERTIES
    PASS_REGULAR_EXPRESSION "^angle (9\\.[5-9]|10\\.[0-4])[0-9]* degrees")
  add_test(NAME UnionOfSpheresExamples.Morph
    COMMAND UnionOfSpheresMorphExample ${in}/RatLungSlice1.mha ${in}/RatLungSlice2.mha
      ${CMAKE_CURRENT_BINARY_DIR}/rat-lung-frame%d.png 3)
  set_tests_properties(UnionOfSpheresExamples.Morph PROPERTIES PASS_REGULAR_EXPRESSION "^3 frames written\n$")
endif()

# In an ITK tree the module's programs have no other place: the uos command line comes with them.
if(ITK_SOURCE_DIR AND NOT TARGET uos)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../apps/uos ${CMAKE_CURRENT_BINARY_DIR}/uos)
endif()
