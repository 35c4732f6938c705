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
  straight_line_planner.cpp
  target_observer.cpp)
add_library(zerog::arm ALIAS zerog_arm)
target_include_directories(zerog_arm PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(zerog_arm PUBLIC zerog::robot ${orocos_kdl_LIBRARIES}
                      PRIVATE urdfdom::urdfdom_model)
zerog_warnings(zerog_arm)
