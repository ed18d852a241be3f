# gridfuse_add_plugin(<name> SOURCES <src>... [LIBRARIES <lib>...] [NO_INSTALL] [OUTPUT_DIR <dir>])
#
# Builds a plugin as two targets:
#   <name>_obj  OBJECT library with the sources (unit tests link it directly)
#   <name>      MODULE library loaded at run time by the gridfuse host
# The module links gridfuse::core, hides every symbol except the exported factory aliases, and
# refuses to link with undefined symbols, so a missing symbol fails at build time, not at dlopen.
# The plugin API version and build fingerprint are stamped by the GRIDFUSE_PLUGIN macro
# (gridfuse/plugin/api.hpp) from the headers the plugin is compiled against (and the yaml-cpp
# version that find_package found for this build).
function(gridfuse_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIR" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "gridfuse_add_plugin(${name}): SOURCES is required")
  endif()
  if(TARGET gridfuse::core)
    set(_core gridfuse::core)
  else()
    set(_core GridFuse::core)
  endif()
  add_library(${name}_obj OBJECT ${ARG_SOURCES})
  target_link_libraries(${name}_obj PUBLIC ${_core} ${ARG_LIBRARIES})
  # Part of the build fingerprint (gridfuse/plugin/api.hpp): yaml-cpp 0.7 has no version macro.
  target_compile_definitions(${name}_obj PUBLIC GRIDFUSE_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
  set_target_properties(${name}_obj PROPERTIES CXX_VISIBILITY_PRESET hidden
                                               VISIBILITY_INLINES_HIDDEN ON
                                               POSITION_INDEPENDENT_CODE ON)
  if(COMMAND gridfuse_set_warnings)
    gridfuse_set_warnings(${name}_obj)
  endif()
  add_library(${name} MODULE $<TARGET_OBJECTS:${name}_obj>)
  target_link_libraries(${name} PRIVATE ${_core} ${ARG_LIBRARIES})
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
  if(ARG_OUTPUT_DIR)
    set(_out ${ARG_OUTPUT_DIR})
  elseif(DEFINED GRIDFUSE_PLUGIN_BUILD_DIR)
    set(_out ${GRIDFUSE_PLUGIN_BUILD_DIR})
  else()
    set(_out ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  # Installed next to the shipped plugins, the module finds libgridfuse_core two folders up.
  set_target_properties(${name} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${_out}
                                           INSTALL_RPATH "$ORIGIN/../..")
  if(NOT ARG_NO_INSTALL AND DEFINED GRIDFUSE_PLUGIN_INSTALL_DIR)
    install(TARGETS ${name} LIBRARY DESTINATION ${GRIDFUSE_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
