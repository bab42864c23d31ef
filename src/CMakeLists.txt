# The non-templated core: everything that includes CGAL is compiled here, once.
find_package(CGAL REQUIRED)

set(UnionOfSpheres_SRCS
  itkUnionOfSpheresAssignment.cxx
  itkUnionOfSpheresBinaryMask.cxx
  itkUnionOfSpheresBoundarySamples.cxx
  itkUnionOfSpheresClosestPoints.cxx
  itkUnionOfSpheresClustering.cxx
  itkUnionOfSpheresCorrespondenceField.cxx
  itkUnionOfSpheresDelaunay.cxx
  itkUnionOfSpheresHeightField.cxx
  itkUnionOfSpheresInterpolation.cxx
  itkUnionOfSpheresMatching.cxx
  itkUnionOfSpheresMeshSpheres.cxx
  itkUnionOfSpheresRegistration.cxx
  itkUnionOfSpheresVolumeIO.cxx
)

if(COMMAND itk_module_add_library)
  itk_module_add_library(UnionOfSpheres ${UnionOfSpheres_SRCS})
  target_link_libraries(UnionOfSpheres PRIVATE CGAL::CGAL)
  return()
endif()

add_library(UnionOfSpheres ${UnionOfSpheres_SRCS})
add_library(UnionOfSpheres::UnionOfSpheres ALIAS UnionOfSpheres)
include(GenerateExportHeader)
generate_export_header(UnionOfSpheres
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/UnionOfSpheresExport.h
  EXPORT_MACRO_NAME UnionOfSpheres_EXPORT)
target_include_directories(UnionOfSpheres PUBLIC
  $<BUILD_INTERFACE:${UnionOfSpheres_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/UnionOfSpheres>)
target_link_libraries(UnionOfSpheres PUBLIC ${ITK_LIBRARIES} PRIVATE CGAL::CGAL)
target_compile_features(UnionOfSpheres PUBLIC cxx_std_17)
set_target_properties(UnionOfSpheres PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS UnionOfSpheres EXPORT UnionOfSpheresTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
