# The scene and sweep parsers on their own: what `zerog check` needs, and all that the fuzz
# targets (tests/fuzz/) link, so their sanitizer build stays small.
add_library(zerog_scene
  scene/key_reference.cpp
  scene/scene.cpp
  scene/sweep.cpp
  scene/yaml_archive.cpp)
add_library(zerog::scene ALIAS zerog_scene)
target_link_libraries(zerog_scene PUBLIC zerog::core zerog::robot zerog::arm yaml-cpp nlohmann_json::nlohmann_json)
zerog_warnings(zerog_scene)

add_library(zerog_sim
  actors.cpp
  arm_check.cpp
  arm_rig.cpp
  batch/batch.cpp
  batch/batch_results.cpp
  batch/trial_pool.cpp
  cage_contacts.cpp
  cage_shadow.cpp
  contact.cpp
  primitive_contact.cpp
  divergence_guard.cpp
  fault_injector.cpp
  faults.cpp
  feasibility.cpp
  file_io.cpp
  ideal.cpp
  probe.cpp
  recorder.cpp
  run.cpp
  comparison.cpp
  limits.cpp
  run_writer.cpp
  script_runner.cpp
  trial.cpp
  trial_base.cpp
  trial_metrics.cpp
  verdict.cpp
  world.cpp)
add_library(zerog::sim ALIAS zerog_sim)
target_link_libraries(zerog_sim PUBLIC zerog::scene zerog::robot zerog::arm yaml-cpp nlohmann_json::nlohmann_json fcl)
zerog_warnings(zerog_sim)
if(MPI_CXX_FOUND)
  target_link_libraries(zerog_sim PUBLIC MPI::MPI_CXX)
  target_compile_definitions(zerog_sim PRIVATE ZEROG_HAVE_MPI)
endif()

# Rendering: GL is opened at run time (dlopen), so only headers, FreeType and libpng link.
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
add_library(zerog_render
  render/capture_view.cpp
  render/font.cpp
  render/frame_io.cpp
  render/frame_source.cpp
  render/gl_api.cpp
  render/gl_context.cpp
  render/mesh.cpp
  render/render_run.cpp
  render/renderer.cpp
  render/shaders.cpp)
add_library(zerog::render ALIAS zerog_render)
target_link_libraries(zerog_render PUBLIC zerog::sim PRIVATE PNG::PNG Freetype::Freetype ${CMAKE_DL_LIBS})
zerog_warnings(zerog_render)

add_executable(zerog cli/zerog_main.cpp)
# zerog plot runs this script; the build puts a copy beside the program.
configure_file(plots/zerog_plot.py ${PROJECT_BINARY_DIR}/zerog_plot.py COPYONLY)
target_compile_definitions(zerog PRIVATE
                           ZEROG_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/plots/zerog_plot.py")
target_link_libraries(zerog PRIVATE zerog::sim zerog::render CLI11::CLI11)
zerog_warnings(zerog)
set_target_properties(zerog PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
