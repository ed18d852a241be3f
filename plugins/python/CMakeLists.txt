# The `python` fusion plugin (README.md): the plugin itself links no Python; its companion library
# python/libgridfuse_python_rule.so holds the pybind11 code and takes the interpreter's symbols
# from the process (an interpreter's, or the libpython the plugin loads into the CLI).
gridfuse_add_plugin(gridfuse_python SOURCES src/python_fusion.cpp LIBRARIES ${CMAKE_DL_LIBS})
get_filename_component(_libpython "${Python3_LIBRARY_RELEASE}" REALPATH)
execute_process(COMMAND objdump -p ${_libpython} OUTPUT_VARIABLE _dyn ERROR_QUIET)
string(REGEX MATCH "SONAME +([^\n ]+)" _ "${_dyn}")
set(_soname ${CMAKE_MATCH_1})
if(NOT _soname)
  get_filename_component(_soname "${_libpython}" NAME)
endif()
target_compile_definitions(gridfuse_python_obj PRIVATE GRIDFUSE_LIBPYTHON="${_soname}")

add_library(gridfuse_python_rule SHARED src/python_rule.cpp)
target_link_libraries(gridfuse_python_rule PRIVATE gridfuse::core pybind11::headers
                                                   Python3::Module)
gridfuse_set_warnings(gridfuse_python_rule)
set_target_properties(gridfuse_python_rule PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${GRIDFUSE_PLUGIN_BUILD_DIR}/python
  INSTALL_RPATH "$ORIGIN/../../..")
install(TARGETS gridfuse_python_rule LIBRARY DESTINATION ${GRIDFUSE_PLUGIN_INSTALL_DIR}/python)
