# libFuzzer targets (ZEROG_FUZZ=ON, clang; run by scripts/fuzz.sh). Each links only the parsers
# (zerog::scene). A clean error is a zerog::SceneError; any other exception, an abort, a
# sanitizer report, a leak or a timeout is a finding.
function(zerog_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE zerog::scene)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  zerog_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

zerog_fuzz_target(scene_fuzz)
zerog_fuzz_target(sweep_fuzz)
zerog_fuzz_target(set_fuzz)
add_custom_target(zerog_fuzz DEPENDS scene_fuzz sweep_fuzz set_fuzz)
