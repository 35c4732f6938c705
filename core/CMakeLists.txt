# What every part shares: the settings protocol (one Visit per spec), rotations and frames, and
# the seeded random streams. Depends on Eigen alone.
add_library(zerog_core
  rotation.cpp
  settings.cpp)
add_library(zerog::core ALIAS zerog_core)
target_include_directories(zerog_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zerog_core PUBLIC Eigen3::Eigen)
zerog_warnings(zerog_core)
