find_package(GTest REQUIRED)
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
  # One ctest entry per test suite, not per test: every process start maps ~270 shared libraries
  # (OpenImageIO, OpenCV, CGAL and their dependencies), 0.7-1.3 s each, which per test was a third
  # of CI's test time. Suites come from the TEST / TEST_F lines of the sources.
  set(suites)
  foreach(src ${sources})
    file(STRINGS ${src} lines REGEX "^TEST(_F)?\\([A-Za-z0-9_]+,")
    foreach(line ${lines})
      string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+),.*" "\\2" suite "${line}")
      list(APPEND suites ${suite})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES suites)
  foreach(suite ${suites})
    add_test(NAME ${suite} COMMAND test_${module} --gtest_filter=${suite}.* --gtest_brief=1)
    set_tests_properties(${suite} PROPERTIES TIMEOUT 1200)
  endforeach()
endforeach()
