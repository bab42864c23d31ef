# ITK Python wrapping of the module: the .wrap files come with the wrapping issue.
itk_wrap_module(UnionOfSpheres)
itk_auto_load_submodules()
itk_end_wrap_module()
