# The module's description for ITK's module system (remote module or ITKModuleExternal builds).
# A short description: the README has semicolons, which would split it into arguments.
set(DOCUMENTATION "Unions of spheres from images and shapes: slice interpolation and morphing, \
registration (rigid to affine, mirror symmetry in 2D and 3D) and shape interpolation, after Tam & \
Fournier and Ranjan & Fournier.")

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
    ITKOptimizersv4
    ITKRegistrationMethodsv4
    ITKConnectedComponents
    ITKThresholding
    ITKIOImageBase
  PRIVATE_DEPENDS
    ITKIOGDCM
    ITKGDCM
  COMPILE_DEPENDS
    ITKQuadEdgeMesh
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
    ITKIOPNG
    ITKIOMeta
    ITKIONIFTI
    ITKIOMeshBase
    ITKIOMeshOFF
    ITKIOGDCM
    ITKGDCM
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
  ENABLE_SHARED
)
