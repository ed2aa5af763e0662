find_package(GTest REQUIRED)
# One test binary per module folder, mirroring the library layout (docs/design.md).
foreach(module core render generator estimator annotator)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  # tests/support holds header-only helpers shared by every test binary (CLI runner, temp dirs).
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE handforge::${module} GTest::gtest_main)
  target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    HANDFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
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

# The PNG encoder's files must decode in OpenCV too (tests/render/png_encoder_test.cpp).
find_package(OpenCV REQUIRED COMPONENTS imgcodecs)
target_link_libraries(test_render PRIVATE opencv_imgcodecs)

# The MAT-file check's compressed fixtures (tests/generator/mat_file_structure_test.cpp).
target_link_libraries(test_generator PRIVATE ZLIB::ZLIB)

# The annotator's web server (docs/annotator.md): the load generator runs as a second process against a
# server the test starts (tests/annotator/web_server_test.cpp), and the browser test drives
# Debian's Chromium with Playwright (tests/web/run.sh installs playwright-core with npm ci).
add_executable(web_load ${CMAKE_CURRENT_SOURCE_DIR}/web/load_frames.cpp)
target_link_libraries(web_load PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
add_dependencies(test_annotator web_load)
target_compile_definitions(test_annotator PRIVATE HANDFORGE_WEB_LOAD="$<TARGET_FILE:web_load>")
add_test(NAME AnnotateBrowserUi
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/run.sh $<TARGET_FILE:handforge> ${CMAKE_CURRENT_BINARY_DIR}/web_ui)
set_tests_properties(AnnotateBrowserUi PROPERTIES TIMEOUT 900)

# The Python package (docs/python.md): its tests read corpora and files this build's handforge
# writes, and install the package into a fresh venv offline. /usr/bin/python3 by name: a python3
# first on PATH may be a build (pyenv, conda) without Debian's numpy, Pillow and torch.
add_test(NAME PythonPackage
         COMMAND /usr/bin/python3 -m pytest python/tests -q
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(PythonPackage PROPERTIES TIMEOUT 600
                     ENVIRONMENT "HANDFORGE_CLI=$<TARGET_FILE:handforge>;PYTHONDONTWRITEBYTECODE=1")

# The installed layout (docs/design.md §1 "Installed layout"): `cmake --install` into a fresh prefix,
# copied elsewhere, `handforge render` and `generate` run from a folder under /tmp.
add_test(NAME InstallPrefix COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(InstallPrefix PROPERTIES TIMEOUT 300 LABELS install)

# A real Slurm run of scripts/distributed/ (docs/distributed.md "Under a real Slurm"): a one-node
# cluster set up and torn down by the script; skipped (exit 77) when it cannot start (not root).
add_test(NAME SlurmCluster COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(SlurmCluster PROPERTIES TIMEOUT 600 LABELS slurm SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# Suites the sanitized run (scripts/run-tests.sh, build/fuzz) leaves out; the release run runs them
# all. Each only repeats under ASan + UBSan code that smaller sanitized suites already run, at a
# cost CI's 30 minutes cannot hold (docs/reliability.md, "What the sanitized run leaves out").
set_property(TEST MeshBuilder TrackSequence AnnotateBrowserUi InstallPrefix SlurmCluster
             APPEND PROPERTY LABELS release_only)
