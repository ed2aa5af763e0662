find_package(GTest REQUIRED)
include(GoogleTest)
# One test binary per module folder, mirroring the library layout (DESIGN.md §1).
foreach(module render generator estimator annotator)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  # tests/support holds header-only helpers shared by every test binary (CLI runner, temp dirs).
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE handforge::${module} GTest::gtest_main)
  target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    HANDFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HANDFORGE_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets"
    HANDFORGE_CLI="$<TARGET_FILE:handforge>")
  add_dependencies(test_${module} handforge)
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
                       TEST_FILTER "-MeshBuilder.*")
endforeach()
# The MeshBuilder tests share one built default mesh (about 10 s to mesh, 5x that under the
# sanitizers): one process for the whole suite builds it once instead of once per test.
add_test(NAME MeshBuilder COMMAND test_render --gtest_filter=MeshBuilder.*)
set_tests_properties(MeshBuilder PROPERTIES TIMEOUT 1200)
