# One libFuzzer executable per fuzz/*_fuzz.cpp (docs/reliability.md, "Fuzzing and sanitizers"):
# fuzz_NAME reads fuzz/corpus/NAME/. Only these link libFuzzer's main (-fsanitize=fuzzer).
file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${harnesses})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${name})
  add_executable(fuzz_${name} ${src})
  target_link_libraries(fuzz_${name} PRIVATE handforge::annotator handforge::estimator handforge::generator)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
