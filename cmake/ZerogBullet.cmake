# Bullet, double precision. Debian ships it as the -float64 libraries; the packaged
# BulletConfig-float64.cmake lists a library that is not shipped (BulletInverseDynamics) and
# gives relative include paths, so it is not used. pkg-config's bullet-float64 carries both the
# libraries and -DBT_USE_DOUBLE_PRECISION; this wraps it in one imported target.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZEROG_BULLET REQUIRED IMPORTED_TARGET bullet-float64>=3.20)
if(NOT TARGET zerog::bullet)
  add_library(zerog::bullet INTERFACE IMPORTED GLOBAL)
  # Bullet's headers are third-party: include them as system headers so our warning set does
  # not report on them.
  target_include_directories(zerog::bullet SYSTEM INTERFACE ${ZEROG_BULLET_INCLUDE_DIRS})
  target_compile_definitions(zerog::bullet INTERFACE BT_USE_DOUBLE_PRECISION)
  target_link_libraries(zerog::bullet INTERFACE BulletDynamics-float64 BulletCollision-float64
                                                LinearMath-float64)
  target_link_directories(zerog::bullet INTERFACE ${ZEROG_BULLET_LIBRARY_DIRS})
endif()
