cmake_minimum_required(VERSION 3.16.3)
# C is needed by the HDF5 check in Debian's ITK configuration.
project(UnionOfSpheres VERSION 0.1.0 LANGUAGES C CXX)

set(UnionOfSpheres_LIBRARIES UnionOfSpheres)
# The ITK modules the command line (apps/uos/) needs beyond the module's public ones: the image,
# mesh and transform IO it registers, and ITK's demons.
set(UnionOfSpheres_CLI_ITK_COMPONENTS ITKImageIntensity ITKIOPNG ITKIOMeta ITKIONIFTI ITKIONRRD ITKIOVTK ITKIOJPEG
  ITKIOTIFF ITKIOGDCM ITKIOMeshBase ITKIOMeshOFF ITKIOMeshOBJ ITKIOMeshVTK ITKIOTransformBase
  ITKIOTransformInsightLegacy ITKPDEDeformableRegistration ITKZLIB)

# (a) Inside an ITK source tree, as a remote module; the example programs, and with them the uos
# command line, come as the module's examples (on with ITK's BUILD_EXAMPLES, as
# Module_UnionOfSpheres_BUILD_EXAMPLES).
if(ITK_SOURCE_DIR OR COMMAND itk_module_impl AND NOT UnionOfSpheres_STANDALONE)
  itk_module_impl()
  itk_module_examples()
  return()
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The ITK modules: those itk-module.cmake declares for the library and its tests (read here with a
# stand-in for ITK's itk_module(), so that the list is kept once; GoogleTest comes from the system),
# and those the command line adds.
macro(itk_module name)
  cmake_parse_arguments(_UnionOfSpheres_Module "EXCLUDE_FROM_DEFAULT;ENABLE_SHARED" "DESCRIPTION"
    "DEPENDS;PRIVATE_DEPENDS;COMPILE_DEPENDS;TEST_DEPENDS" ${ARGN})
  set(UnionOfSpheres_LIBRARY_ITK_COMPONENTS ${_UnionOfSpheres_Module_DEPENDS} ${_UnionOfSpheres_Module_PRIVATE_DEPENDS}
    ${_UnionOfSpheres_Module_COMPILE_DEPENDS})
  set(UnionOfSpheres_TEST_ITK_COMPONENTS ${_UnionOfSpheres_Module_TEST_DEPENDS})
endmacro()
include(${CMAKE_CURRENT_SOURCE_DIR}/itk-module.cmake)
list(REMOVE_ITEM UnionOfSpheres_TEST_ITK_COMPONENTS ITKTestKernel ITKGoogleTest)
set(UnionOfSpheres_ITK_COMPONENTS ${UnionOfSpheres_LIBRARY_ITK_COMPONENTS} ${UnionOfSpheres_TEST_ITK_COMPONENTS}
  ${UnionOfSpheres_CLI_ITK_COMPONENTS})
list(REMOVE_DUPLICATES UnionOfSpheres_ITK_COMPONENTS)
find_package(ITK 5.2 REQUIRED COMPONENTS ${UnionOfSpheres_ITK_COMPONENTS})

# (b) Standalone against an ITK that ships ITKModuleExternal.cmake; uos as in (a), on by default.
if(EXISTS "${ITK_CMAKE_DIR}/ITKModuleExternal.cmake" AND NOT UnionOfSpheres_STANDALONE)
  list(APPEND CMAKE_MODULE_PATH ${ITK_CMAKE_DIR})
  include(ITKModuleExternal)
  option(Module_UnionOfSpheres_BUILD_EXAMPLES "Build the example programs and the uos command line" ON)
  if(Module_UnionOfSpheres_BUILD_EXAMPLES)
    add_subdirectory(apps/uos)
    add_subdirectory(examples)
  endif()
  return()
endif()

# (c) Plain standalone build, e.g. against Debian's ITK 5.2, which lacks ITKModuleExternal.cmake.
# The library links the ITK modules it needs, not those its tests and the command line add, and
# registers no image IO: a program does. The tests, uos and the examples each find what they add
# and register its IO in their own directory, as any program using the module does:
# uos_use_itk(COMPONENTS...).
macro(uos_use_itk)
  find_package(ITK 5.2 REQUIRED COMPONENTS ${UnionOfSpheres_LIBRARY_ITK_COMPONENTS} ${ARGN})
  include(${ITK_USE_FILE})
  # The module's code is compiled with the warning flags an ITK tree gives it; ITK's headers are
  # system headers here, so that what warns is the module's own code (ITK 5.2 warns in itkSize.h).
  include_directories(SYSTEM ${ITK_INCLUDE_DIRS})
endmacro()
set(ITK_NO_IO_FACTORY_REGISTER_MANAGER ON)
uos_use_itk()
set(ITK_NO_IO_FACTORY_REGISTER_MANAGER OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wall -Wcast-align -Wctad-maybe-unsupported -Wdisabled-optimization -Wextra -Wformat=2
    -Wno-format-nonliteral -Wno-strict-overflow -Woverloaded-virtual -Wpointer-arith -Wshadow -Wstrict-null-sentinel
    -Wunused -Wwrite-strings)
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
option(BUILD_SHARED_LIBS "Build the UnionOfSpheres library shared (keeps CGAL's link private)" ON)
option(BUILD_TESTING "Build the tests" ON)
option(UnionOfSpheres_BUILD_APPLICATION "Build the uos command line (apps/uos)" ON)
option(UnionOfSpheres_BUILD_EXAMPLES "Build the example programs (examples/)" ON)
option(UnionOfSpheres_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(UnionOfSpheres_SANITIZE)
  # Pointer overflow stays recoverable so that one finding inside ITK 5.2 can be suppressed
  # (.ci/ubsan-suppressions.txt); every other UBSan finding stops the test. float-cast-overflow
  # (a NaN or out-of-range value cast to an integer) is not part of "undefined"; it is added.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined,float-cast-overflow -fsanitize-recover=pointer-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(BUILD_TESTING)
  enable_testing()
endif()
add_subdirectory(src)
if(UnionOfSpheres_BUILD_APPLICATION OR BUILD_TESTING)
  add_subdirectory(apps/uos) # without BUILD_APPLICATION, only the tests of its file checks
endif()
if(UnionOfSpheres_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BUILD_TESTING)
  add_subdirectory(test)
endif()

# API documentation (cmake --build build --target doxygen), ITK's way; every public class and
# member must be documented: an undocumented one, an unknown command or a wrong \param fails the
# target. ITK's Set/Get macros are expanded as ITK's own Doxygen configuration does, and a comment
# at the head of a member group (/**@{*/ ... /**@}*/) documents each of its members.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME UnionOfSpheres)
  set(DOXYGEN_PROJECT_BRIEF "Unions of spheres for ITK")
  set(DOXYGEN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/doc)
  set(DOXYGEN_FILE_PATTERNS *.h)
  set(DOXYGEN_EXTRACT_ALL NO)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED YES)
  set(DOXYGEN_WARN_IF_DOC_ERROR YES)
  set(DOXYGEN_DISTRIBUTE_GROUP_DOC YES)
  set(DOXYGEN_WARN_AS_ERROR FAIL_ON_WARNINGS)
  set(DOXYGEN_HAVE_DOT NO)
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_QUIET YES)
  set(DOXYGEN_MACRO_EXPANSION YES)
  set(DOXYGEN_EXPAND_ONLY_PREDEF YES)
  set(DOXYGEN_PREDEFINED
    "ITK_DISALLOW_COPY_AND_MOVE(x)="
    "itkNewMacro(x)=static Pointer New()\\;"
    "itkTypeMacro(x,y)=const char * GetNameOfClass() const override\\;"
    "itkSetMacro(name,type)=virtual void Set##name(type _arg)\\;"
    "itkGetConstMacro(name,type)=virtual type Get##name() const\\;"
    "itkGetConstReferenceMacro(name,type)=virtual const type & Get##name() const\\;"
    "itkBooleanMacro(name)=virtual void name##On()\\; virtual void name##Off()\\;"
    "itkSetClampMacro(name,type,min,max)=virtual void Set##name(type _arg)\\;"
    "itkSetObjectMacro(name,type)=virtual void Set##name(type * _arg)\\;"
    "itkSetConstObjectMacro(name,type)=virtual void Set##name(const type * _arg)\\;"
    "itkGetConstObjectMacro(name,type)=virtual const type * Get##name() const\\;"
    "itkGetModifiableObjectMacro(name,type)=virtual type * GetModifiable##name()\\; virtual const type * Get##name() const\\;"
    "itkSetStringMacro(name)=virtual void Set##name(const char * _arg)\\; virtual void Set##name(const std::string & _arg)\\;"
    "itkGetStringMacro(name)=virtual const char * Get##name() const\\;"
    "itkSetEnumMacro(name,type)=virtual void Set##name(const type _arg)\\;"
    "itkGetEnumMacro(name,type)=virtual type Get##name() const\\;"
    "ITK_TEMPLATE_EXPORT=" "UnionOfSpheres_EXPORT=" "ITKv5_CONST=const")
  doxygen_add_docs(doxygen ${PROJECT_SOURCE_DIR}/include COMMENT "API documentation in ${CMAKE_BINARY_DIR}/doc/html")
endif()

# Installed package: find_package(UnionOfSpheres) gives the target UnionOfSpheres::UnionOfSpheres.
set(UnionOfSpheres_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/UnionOfSpheres)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/UnionOfSpheres)
install(FILES ${CMAKE_BINARY_DIR}/src/UnionOfSpheresExport.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/UnionOfSpheres)
install(EXPORT UnionOfSpheresTargets NAMESPACE UnionOfSpheres:: DESTINATION ${UnionOfSpheres_INSTALL_CMAKE_DIR})
get_target_property(UnionOfSpheres_LIBRARY_TYPE UnionOfSpheres TYPE)
if(UnionOfSpheres_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  set(UnionOfSpheres_STATIC ON)
else()
  set(UnionOfSpheres_STATIC OFF)
endif()
configure_package_config_file(cmake/UnionOfSpheresConfig.cmake.in
  ${CMAKE_BINARY_DIR}/UnionOfSpheresConfig.cmake
  INSTALL_DESTINATION ${UnionOfSpheres_INSTALL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/UnionOfSpheresConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/UnionOfSpheresConfig.cmake ${CMAKE_BINARY_DIR}/UnionOfSpheresConfigVersion.cmake
  DESTINATION ${UnionOfSpheres_INSTALL_CMAKE_DIR})
