# The module's description for ITK's module system (remote module or ITKModuleExternal builds).
get_filename_component(MY_CURRENT_DIR "${CMAKE_CURRENT_LIST_FILE}" PATH)
file(READ "${MY_CURRENT_DIR}/README.md" DOCUMENTATION)

itk_module(UnionOfSpheres
  DEPENDS
    ITKCommon
    ITKMesh
    ITKImageFunction
    ITKDistanceMap
    ITKImageGrid
    ITKEigen3
    ITKTransform
    ITKMetricsv4
    ITKConnectedComponents
    ITKThresholding
  COMPILE_DEPENDS
    ITKImageSources
    ITKQuadEdgeMesh
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
    ITKOptimizersv4
    ITKRegistrationMethodsv4
    ITKIOPNG
    ITKIOMeta
    ITKIONIFTI
    ITKIOMeshBase
    ITKIOMeshOFF
    ITKIOGDCM
    ITKZLIB
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
  ENABLE_SHARED
)
