# The shipped arm's URDF is compiled into the program, so `zerog` runs from any directory.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/models/space_arm7.urdf ZEROG_ARM_URDF)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/arm/space_arm7_urdf.inc
     CONTENT "R\"urdf(@ZEROG_ARM_URDF@)urdf\"\n" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS models/space_arm7.urdf)

add_library(zerog_arm
  arm_model.cpp
  capture_law.cpp
  capture_planner.cpp
  gripper.cpp
  kinematics.cpp
  mesh_geometry.cpp
  resource_path.cpp
  straight_line_planner.cpp
  target_observer.cpp)
add_library(zerog::arm ALIAS zerog_arm)
target_include_directories(zerog_arm PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# assimp reads the mesh files of URDF links; tinyxml (urdfdom's own XML parser) gives the lines of
# URDF elements for messages; Bullet's LinearMath (through zerog::robot) computes convex hulls.
pkg_check_modules(ZEROG_ASSIMP REQUIRED IMPORTED_TARGET assimp>=5.0)
pkg_check_modules(ZEROG_TINYXML REQUIRED IMPORTED_TARGET tinyxml)
target_link_libraries(zerog_arm PUBLIC zerog::robot ${orocos_kdl_LIBRARIES}
                      PRIVATE urdfdom::urdfdom_model PkgConfig::ZEROG_ASSIMP PkgConfig::ZEROG_TINYXML)
zerog_warnings(zerog_arm)
