# The `gridfuse` Python package: gridfuse/__init__.py (the API) over the _core extension module.
# Built into <build>/python/gridfuse, so `PYTHONPATH=<build>/python` imports it from the build tree.
set(_pkg ${CMAKE_BINARY_DIR}/python/gridfuse)
pybind11_add_module(gridfuse_python_module MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(gridfuse_python_module PRIVATE gridfuse::core gridfuse::report)
gridfuse_set_warnings(gridfuse_python_module)
set_target_properties(gridfuse_python_module PROPERTIES OUTPUT_NAME _core
                                                        LIBRARY_OUTPUT_DIRECTORY ${_pkg})
configure_file(gridfuse/__init__.py ${_pkg}/__init__.py COPYONLY)

# Installed where Debian's python3 looks for packages of this prefix:
# /usr/local/lib/python3.X/dist-packages for the default prefix, /usr/lib/python3.X/dist-packages
# for /usr.
set(GRIDFUSE_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the gridfuse package (relative to the prefix)")
file(RELATIVE_PATH _to_lib ${CMAKE_INSTALL_PREFIX}/${GRIDFUSE_PYTHON_INSTALL_DIR}/gridfuse
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(gridfuse_python_module PROPERTIES INSTALL_RPATH "$ORIGIN/${_to_lib}")
install(TARGETS gridfuse_python_module LIBRARY DESTINATION ${GRIDFUSE_PYTHON_INSTALL_DIR}/gridfuse)
install(FILES gridfuse/__init__.py DESTINATION ${GRIDFUSE_PYTHON_INSTALL_DIR}/gridfuse)

# pytest suites of the package, the python plugin and the examples, against this build (CLI and
# package); nothing is written into the source tree, and each suite has its own temporary folder
# (concurrent pytest runs sharing one would remove each other's).
if(GRIDFUSE_BUILD_TESTS)
  set(_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "GRIDFUSE_CLI=$<TARGET_FILE:gridfuse>"
           "PYTHONDONTWRITEBYTECODE=1" "GRIDFUSE_PLUGIN_PATH=")
  foreach(_suite api:tests/python plugin:plugins/python/test examples:examples/python)
    string(REPLACE ":" ";" _parts ${_suite})
    list(GET _parts 0 _name)
    list(GET _parts 1 _dir)
    add_test(NAME python_${_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     --basetemp=${CMAKE_BINARY_DIR}/pytest-${_name} ${PROJECT_SOURCE_DIR}/${_dir}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(python_${_name} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 600)
  endforeach()
endif()
