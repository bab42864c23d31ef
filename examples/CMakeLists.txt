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
  uosVolumes.cxx
)
target_link_libraries(uos PRIVATE UnionOfSpheres ${ITK_LIBRARIES})
target_compile_definitions(uos PRIVATE UnionOfSpheres_DATA_DIR="${PROJECT_SOURCE_DIR}/test/Input")
install(TARGETS uos RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
