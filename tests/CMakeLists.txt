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
  robot/ft_sensor_test.cpp
  robot/mixer_test.cpp
  robot/rotors_test.cpp
  robot/sensors_test.cpp
  robot/servo_test.cpp
  robot/state_estimator_test.cpp
  robot/zero_g_emulator_test.cpp)

zerog_test_executable(core_tests
  core/rotation_test.cpp)

zerog_test_executable(arm_tests
  arm/capture_planner_test.cpp
  arm/kinematics_test.cpp
  arm/arm_model_test.cpp
  arm/mesh_geometry_test.cpp
  arm/panda_model_test.cpp
  arm/resource_path_test.cpp)

zerog_test_executable(sim_tests
  sim/arm_check_test.cpp
  sim/batch/batch_test.cpp
  sim/batch/reliability_test.cpp
  sim/capture_test.cpp
  sim/cage_shadow_test.cpp
  sim/contact_test.cpp
  sim/primitive_contact_test.cpp
  sim/determinism_test.cpp
  sim/faults_test.cpp
  sim/file_io_test.cpp
  sim/ideal_test.cpp
  sim/limits_test.cpp
  sim/scene/scene_test.cpp
  sim/self_collision_test.cpp
  sim/trial_property_test.cpp
  sim/trial_test.cpp
  sim/verdict_test.cpp)

# No heap allocation inside a trial's step: its own executable, because it replaces malloc and
# its kin to count them. Exported symbols name the allocating frames.
# Not in the sanitizer builds: AddressSanitizer owns malloc there.
if(NOT ZEROG_SANITIZE AND NOT ZEROG_FUZZ)
  add_executable(allocation_tests sim/allocation_test.cpp)
  target_link_libraries(allocation_tests PRIVATE zerog::sim GTest::gtest_main ${CMAKE_DL_LIBS})
  target_compile_definitions(allocation_tests PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(allocation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(allocation_tests PROPERTIES ENABLE_EXPORTS ON)
  zerog_warnings(allocation_tests)
  gtest_discover_tests(allocation_tests DISCOVERY_TIMEOUT 60)
endif()

# Sweep files and the generated key reference (docs/scene_keys.md): the parsers alone.
add_executable(spec_tests sim/scene/keys_test.cpp sim/scene/sweep_test.cpp)
target_link_libraries(spec_tests PRIVATE zerog::scene GTest::gtest_main)
target_compile_definitions(spec_tests PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(spec_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
zerog_warnings(spec_tests)
gtest_discover_tests(spec_tests DISCOVERY_TIMEOUT 60)

# Rendering (sim/render/). Mesa's own allocations left at exit (LLVM's JIT, the driver) are not
# ours to report: LeakSanitizer suppresses leaks whose stack is entirely inside those libraries.
add_executable(render_tests sim/render/mesh_test.cpp sim/render/render_test.cpp)
target_link_libraries(render_tests PRIVATE zerog::render GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
zerog_warnings(render_tests)
set(zerog_render_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_mesa.supp")
if(ZEROG_SANITIZE)
  # LeakSanitizer's exit-time tracer crashes (signal 11, before any report) stopping Mesa's
  # threads in the replay test under ctest: the render tests keep AddressSanitizer and UBSan,
  # without the leak check.
  set(zerog_render_env "ASAN_OPTIONS=detect_leaks=0")
endif()
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                     "${zerog_render_env}")

# A GALLIUM_DRIVER that Mesa does not have crashed inside OSMesa: now a note and llvmpipe.
add_test(NAME cli.render_with_a_bogus_gallium_driver
         COMMAND sh -c "rm -rf cg && GALLIUM_DRIVER=bogus $<TARGET_FILE:zerog> render ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --set duration_s=0.1 --out cg --no-video --quiet 2>&1; echo exit $?")
set_tests_properties(cli.render_with_a_bogus_gallium_driver PROPERTIES
                     PASS_REGULAR_EXPRESSION "GALLIUM_DRIVER=bogus is not one of.*exit 0"
                     ENVIRONMENT "${zerog_render_env}")

# The command line: every shipped scene validates; bad input exits 2 with file, line and key.
# The shipped panda arm is written by a script from its DH table: the script, run again, writes
# the shipped files byte for byte (edit the script, not its output).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME arm.panda_files_are_the_scripts_output
           COMMAND sh -c "rm -rf panda_regen && ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_panda_arm.py panda_regen && diff -r panda_regen ${PROJECT_SOURCE_DIR}/arm/models/panda && echo same")
  set_tests_properties(arm.panda_files_are_the_scripts_output PROPERTIES PASS_REGULAR_EXPRESSION "same")
endif()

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
# Command line errors exit 2, as documented (CLI11's own codes are 104, 105, ...); a seed is an
# integer from 0 to 2^64 - 1, neither wrapped nor clamped.
add_test(NAME cli.command_line_errors_exit_2
         COMMAND sh -c "$<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --out x --bogus >/dev/null 2>&1; a=$?; $<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --out x --seed -1 2>&1; b=$?; $<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --out x --seed 18446744073709551616 >/dev/null 2>&1; echo exits $a $b $?")
set_tests_properties(cli.command_line_errors_exit_2 PROPERTIES PASS_REGULAR_EXPRESSION
                     "--seed: '-1' is not an integer from 0 to 18446744073709551615.*exits 2 2 2")
# A run never writes over a user's files: a folder holding other files is refused (exit 2).
add_test(NAME cli.run_refuses_a_users_folder
         COMMAND sh -c "rm -rf cu && mkdir cu && echo mine > cu/notes.txt && $<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --set duration_s=0.1 --out cu 2>&1; echo exit $? && cat cu/notes.txt")
set_tests_properties(cli.run_refuses_a_users_folder PROPERTIES PASS_REGULAR_EXPRESSION
                     "cu: holds files that are not a zerog output.*exit 2.*mine")
add_test(NAME cli.bad_set_message
         COMMAND sh -c "$<TARGET_FILE:zerog> check ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --set drone.airframe.mass_kg=-1 2>&1; test $? -eq 2")
set_tests_properties(cli.bad_set_message PROPERTIES PASS_REGULAR_EXPRESSION
                     "--set drone.airframe.mass_kg=-1: drone.airframe.mass_kg: '-1' must be > 0")
add_test(NAME cli.bad_fault_message
         COMMAND sh -c "$<TARGET_FILE:zerog> check ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_fault.yaml 2>&1; test $? -eq 2")
set_tests_properties(cli.bad_fault_message PROPERTIES PASS_REGULAR_EXPRESSION
                     "bad_fault.yaml:6: faults.0.rotor: '5' must be in \\[1, 4\\]")
# A diverged run (a contact law 1e6 times too stiff for the 1 ms step blows up at the strike)
# exits 1 with its one-line reason on stderr, and a batch records the diverged trial and goes on.
set(stiff "--set contact.stiffness_N_m=1e9 --set probe.start_s=6.2 --set probe.speed_m_s=1 --set duration_s=7")
add_test(NAME cli.diverged_run_exits_1_with_its_reason
         COMMAND sh -c "rm -rf cdiv && $<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/probe_impact.yaml ${stiff} --out cdiv 2>cdiv.err >/dev/null; rc=$?; cat cdiv.err; test $rc -eq 1 && test $(wc -l < cdiv.err) -eq 1")
set_tests_properties(cli.diverged_run_exits_1_with_its_reason PROPERTIES PASS_REGULAR_EXPRESSION
                     "^zerog: diverged: step [0-9]+ \\(t = [0-9.]+ s\\), [a-z /]+: [^=]+ = ")
add_test(NAME cli.run_writes_outputs
         COMMAND sh -c "rm -rf cli_run && $<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/thrust_stand.yaml --out cli_run && test -s cli_run/summary.json && test -s cli_run/timeseries.csv && test -s cli_run/events.jsonl && $<TARGET_FILE:zerog> check cli_run/scene.yaml")

# The key reference: docs/scene_keys.md is what `zerog keys --markdown` prints.
add_test(NAME cli.keys_markdown_is_the_docs
         COMMAND sh -c "$<TARGET_FILE:zerog> keys --markdown | cmp - ${PROJECT_SOURCE_DIR}/docs/scene_keys.md")
add_test(NAME cli.keys_lists_scene_and_sweep_keys COMMAND zerog keys)
set_tests_properties(cli.keys_lists_scene_and_sweep_keys PROPERTIES PASS_REGULAR_EXPRESSION
                     "physics\\.dt_s +number +0\\.001 +in \\[1e-05, 0\\.01\\] +s")

# zerog arm check: 0 with a report that ends in the pose to paste; 3 when the arm cannot reach.
add_test(NAME cli.arm_check_reports_and_exits_by_its_finding
         COMMAND sh -c "$<TARGET_FILE:zerog> arm check ${PROJECT_SOURCE_DIR}/scenes/capture_tumble.yaml | grep -q 'arm.initial_joints_deg: \\[' && $<TARGET_FILE:zerog> arm check ${PROJECT_SOURCE_DIR}/scenes/capture_tumble.yaml --set 'arm.base_position_m=[5,0,0.35]' > /dev/null; echo exit $?")
set_tests_properties(cli.arm_check_reports_and_exits_by_its_finding PROPERTIES
                     PASS_REGULAR_EXPRESSION "^exit 3")

# Batches from the command line: 1 and 2 jobs agree, and a batch torn mid-write resumes to the
# same files as an uninterrupted one.
set(small_sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_small.yaml)
add_test(NAME cli.batch_jobs_agree
         COMMAND sh -c "rm -rf cb1 cb2 && $<TARGET_FILE:zerog> batch ${small_sweep} --out cb1 --jobs 1 --quiet && $<TARGET_FILE:zerog> batch ${small_sweep} --out cb2 --jobs 2 --quiet && cmp cb1/results.jsonl cb2/results.jsonl && cmp cb1/summary.json cb2/summary.json")
add_test(NAME cli.batch_resume_after_torn_write
         COMMAND sh -c "rm -rf cr1 cr2 && $<TARGET_FILE:zerog> batch ${small_sweep} --out cr1 --quiet && mkdir cr2 && cp cr1/batch.json cr2/ && head -c -150 cr1/results.jsonl > cr2/results.jsonl && $<TARGET_FILE:zerog> batch ${small_sweep} --out cr2 --resume --quiet && cmp cr1/results.jsonl cr2/results.jsonl && cmp cr1/results.csv cr2/results.csv && cmp cr1/summary.json cr2/summary.json")
add_test(NAME cli.bad_sweep_message
         COMMAND sh -c "printf 'base: ../../scenes/probe_impact.yaml\\ngrid:\\n  - {key: probe.speed_m_s, valus: [1]}\\n' > bad_sweep.yaml && $<TARGET_FILE:zerog> batch bad_sweep.yaml --out cbad 2>&1; test $? -eq 2")
set_tests_properties(cli.bad_sweep_message PROPERTIES PASS_REGULAR_EXPRESSION
                     "bad_sweep.yaml:3: grid.0.valus: unknown key")

# The MPI engine: 2 and 3 ranks (one coordinator, dynamic hand-out) give the thread pool's files.
find_program(ZEROG_MPIRUN mpirun)
if(MPI_CXX_FOUND AND ZEROG_MPIRUN)
  set(mpirun_cmd "${ZEROG_MPIRUN} --allow-run-as-root --oversubscribe")
  add_test(NAME cli.batch_mpi_agrees
           COMMAND sh -c "rm -rf cm0 cm2 cm3 && $<TARGET_FILE:zerog> batch ${small_sweep} --out cm0 --jobs 2 --quiet && ${mpirun_cmd} -np 2 $<TARGET_FILE:zerog> batch ${small_sweep} --out cm2 --quiet && ${mpirun_cmd} -np 3 $<TARGET_FILE:zerog> batch ${small_sweep} --out cm3 --quiet && cmp cm0/results.jsonl cm2/results.jsonl && cmp cm0/results.jsonl cm3/results.jsonl && cmp cm0/summary.json cm3/summary.json")
  # OpenMPI's own allocations at finalize are not ours to report.
  set_tests_properties(cli.batch_mpi_agrees PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# zerog plot (matplotlib) on every shipped scene and a batch, where Debian's python3 has it.
find_program(ZEROG_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ZEROG_DEBIAN_PYTHON)
  # A run killed mid-write leaves a torn timeseries: plot says so in one line and exits 2.
  add_test(NAME plots.torn_run_is_an_error_not_a_traceback
           COMMAND sh -c "rm -rf ct && $<TARGET_FILE:zerog> run ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --set duration_s=0.5 --out ct >/dev/null && head -c 2000 ct/timeseries.csv > ct/t && mv ct/t ct/timeseries.csv && $<TARGET_FILE:zerog> plot ct 2>&1; echo exit $?")
  set_tests_properties(plots.torn_run_is_an_error_not_a_traceback PROPERTIES
                       PASS_REGULAR_EXPRESSION "a file cannot be read as zerog wrote it.*exit 2"
                       FAIL_REGULAR_EXPRESSION "Traceback")
  add_test(NAME plots.every_scene_and_a_batch
           COMMAND ${ZEROG_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_test.py
                   $<TARGET_FILE:zerog> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plot_runs)
endif()

# The Python module (python/, tests/python/): pytest against the module in the build tree and
# the zerog program beside it; skipped, with a message, without the module or pytest.
if(TARGET zerog_python)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE zerog_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(zerog_no_pytest EQUAL 0)
    add_test(NAME python.pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ZEROG_BIN=$<TARGET_FILE:zerog>;ZEROG_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  else()
    message(STATUS "zerog: python3-pytest or python3-numpy not found; the Python tests are skipped")
  endif()
endif()
