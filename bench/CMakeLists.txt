find_package(benchmark REQUIRED)

# Kernels: one drone multibody step, one controller tick, the allocator, the virtual body, the
# contact queries (Google Benchmark).
add_executable(zerog_kernels_bench kernels_bench.cpp)
target_link_libraries(zerog_kernels_bench PRIVATE zerog::sim benchmark::benchmark)
zerog_warnings(zerog_kernels_bench)

# End to end: a whole trial against bare Bullet stepping of the same multibody, same process.
add_executable(zerog_trial_bench trial_bench.cpp)
target_link_libraries(zerog_trial_bench PRIVATE zerog::sim)
target_compile_definitions(zerog_trial_bench PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The meshed arm's generated files (tests/meshed_arm.hpp), shared with the tests.
target_include_directories(zerog_trial_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
zerog_warnings(zerog_trial_bench)

# Rendering: whole frames of a capture against clear + readback on the same GL context.
add_executable(zerog_render_bench render_bench.cpp)
target_link_libraries(zerog_render_bench PRIVATE zerog::render)
target_compile_definitions(zerog_render_bench PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zerog_warnings(zerog_render_bench)

# Batches: trials/s with 1 and 2 jobs, and how a trial's cost grows with its duration and with
# the primitives in the cage's contact world.
add_executable(zerog_batch_bench batch_bench.cpp)
target_link_libraries(zerog_batch_bench PRIVATE zerog::sim)
target_compile_definitions(zerog_batch_bench PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zerog_warnings(zerog_batch_bench)

# The MuJoCo yardstick, only where MuJoCo is installed (Debian 12: libmujoco-dev); never needed
# to build or test: zerog's capture trial and MuJoCo stepping a model of the same scene, same
# steps, same process. Found by header and library: the Debian package's CMake config names an
# include folder (libqhull_r) the package does not install.
find_path(ZEROG_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(ZEROG_MUJOCO_LIBRARY mujoco)
if(ZEROG_MUJOCO_INCLUDE AND ZEROG_MUJOCO_LIBRARY)
  add_executable(zerog_mujoco_bench mujoco_bench.cpp)
  target_include_directories(zerog_mujoco_bench SYSTEM PRIVATE ${ZEROG_MUJOCO_INCLUDE})
  target_link_libraries(zerog_mujoco_bench PRIVATE zerog::sim ${ZEROG_MUJOCO_LIBRARY})
  target_compile_definitions(zerog_mujoco_bench PRIVATE ZEROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  zerog_warnings(zerog_mujoco_bench)
  message(STATUS "zerog: MuJoCo found (${ZEROG_MUJOCO_LIBRARY}); building zerog_mujoco_bench")
endif()
