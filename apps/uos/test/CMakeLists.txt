# The unit tests of the application's file checks: one GoogleTest executable, from the system.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(uosGTests uosFileChecksGTest.cxx)
target_include_directories(uosGTests PRIVATE ${UnionOfSpheres_SOURCE_DIR}/test)
# The library's test helpers read their inputs from here.
target_compile_definitions(uosGTests PRIVATE UnionOfSpheres_TEST_INPUT="${UnionOfSpheres_SOURCE_DIR}/test/Input")
target_link_libraries(uosGTests PRIVATE uosFileChecks GTest::gtest_main)
gtest_discover_tests(uosGTests DISCOVERY_TIMEOUT 60)
