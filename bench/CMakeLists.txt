find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE handforge::render benchmark::benchmark)
endforeach()
# bench_estimator measures the forest estimators (estimator module) and generates its own corpus.
target_link_libraries(bench_estimator PRIVATE handforge::estimator)
target_compile_definitions(bench_estimator PRIVATE HANDFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_posedb / bench_fit measure the annotator's pose database (generator) and PSO / IK fitting (annotator).
target_link_libraries(bench_posedb PRIVATE handforge::generator)
target_link_libraries(bench_fit PRIVATE handforge::annotator)
# bench_png renders default-config frames (generator) and writes them with both PNG writers.
target_link_libraries(bench_png PRIVATE handforge::generator OpenImageIO::OpenImageIO)
target_compile_definitions(bench_png PRIVATE HANDFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_sampling measures the generator's per-frame sampling.
target_link_libraries(bench_sampling PRIVATE handforge::generator)
