find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per source folder; test files mirror the source files.
function(zerog_test_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE zerog::sim GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  zerog_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

zerog_test_executable(robot_tests
  robot/allocator_test.cpp
  robot/free_body_test.cpp
  robot/controller_test.cpp
  robot/drone_test.cpp
  robot/mixer_test.cpp
  robot/rotation_test.cpp
  robot/rotors_test.cpp
  robot/sensors_test.cpp
  robot/servo_test.cpp)

zerog_test_executable(arm_tests
  arm/kinematics_test.cpp)

zerog_test_executable(sim_tests
  sim/capture_test.cpp
  sim/contact_test.cpp
  sim/determinism_test.cpp
  sim/ideal_test.cpp
  sim/scene_test.cpp
  sim/trial_test.cpp)

# The command line: every shipped scene validates; bad input exits 2 with file, line and key.
file(GLOB shipped_scenes ${PROJECT_SOURCE_DIR}/scenes/*.yaml)
foreach(scene ${shipped_scenes})
  get_filename_component(stem ${scene} NAME_WE)
  add_test(NAME cli.check.${stem} COMMAND zerog check ${scene})
endforeach()
add_test(NAME cli.bad_scene_exit_code
         COMMAND zerog check ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown_key.yaml)
set_tests_properties(cli.bad_scene_exit_code PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.bad_scene_message
         COMMAND sh -c "$<TARGET_FILE:zerog> check ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown_key.yaml 2>&1; test $? -eq 2")
set_tests_properties(cli.bad_scene_message PROPERTIES PASS_REGULAR_EXPRESSION
                     "unknown_key.yaml:6: drone.airframe.mas_kg: unknown key")
add_test(NAME cli.bad_set_message
         COMMAND sh -c "$<TARGET_FILE:zerog> check ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --set drone.airframe.mass_kg=-1 2>&1; test $? -eq 2")
set_tests_properties(cli.bad_set_message PROPERTIES PASS_REGULAR_EXPRESSION
                     "--set drone.airframe.mass_kg=-1: drone.airframe.mass_kg: '-1' must be > 0")
add_test(NAME cli.run_writes_outputs
         COMMAND sh -c "rm -rf cli_run && $<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/thrust_stand.yaml --out cli_run && test -s cli_run/summary.json && test -s cli_run/timeseries.csv && test -s cli_run/events.jsonl && $<TARGET_FILE:zerog> check cli_run/scene.yaml")
