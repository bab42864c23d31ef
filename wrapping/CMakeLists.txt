# ITK Python wrapping of the module (built inside an ITK tree, or with ITK's Python build tools,
# when wrapping is on). Every .wrap file here is also compiled as explicit instantiations by the
# test build (test/WrappingInstantiations.cmake), so none names a class or type that does not
# compile.
itk_wrap_module(UnionOfSpheres)
# The plain structs and the base classes first: the filters' wrappers take them and derive from
# them.
set(WRAPPER_SUBMODULE_ORDER
  itkUnionOfSpheresPlainTypes
  itkUnionOfSpheres
  itkUnionOfSpheresBases
)
itk_auto_load_submodules()
itk_end_wrap_module()
