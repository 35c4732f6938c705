# The Python module: the package python/zerog/ (pure Python: read_run and the package's face)
# around the extension zerog._core (zerog_module.cpp), laid out in the build tree as
# build/python/zerog/ so that PYTHONPATH=build/python imports it, and installed by
# `cmake --install` into ZEROG_PYTHON_INSTALL_DIR (relative to the prefix).
# The default is where Debian's python3 looks under the default prefix /usr/local
# (/usr/local/lib/python3.11/dist-packages).
set(ZEROG_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "Where `cmake --install` puts the Python package, relative to the install prefix")

# NO_EXTRAS: no link-time optimisation (the libraries it links are not LTO objects anyway).
pybind11_add_module(zerog_python NO_EXTRAS zerog_module.cpp)
target_link_libraries(zerog_python PRIVATE zerog::sim)
zerog_warnings(zerog_python)
set(zerog_python_dir ${PROJECT_BINARY_DIR}/python/zerog)
set_target_properties(zerog_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${zerog_python_dir})
set(zerog_python_sources zerog/__init__.py zerog/examples.py)
foreach(f ${zerog_python_sources})
  configure_file(${f} ${PROJECT_BINARY_DIR}/python/${f} COPYONLY)
endforeach()

install(TARGETS zerog_python LIBRARY DESTINATION ${ZEROG_PYTHON_INSTALL_DIR}/zerog)
install(FILES ${zerog_python_sources} DESTINATION ${ZEROG_PYTHON_INSTALL_DIR}/zerog)
