add_library(zerog_robot
  allocator.cpp
  free_body.cpp
  ft_sensor.cpp
  controller.cpp
  drone.cpp
  mixer.cpp
  rotors.cpp
  sensors.cpp
  servo.cpp
  state_estimator.cpp
  zero_g_emulator.cpp)
add_library(zerog::robot ALIAS zerog_robot)
target_include_directories(zerog_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zerog_robot PUBLIC zerog::core Eigen3::Eigen zerog::bullet)
zerog_warnings(zerog_robot)
