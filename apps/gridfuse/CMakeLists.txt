# The `gridfuse` CLI: one file per subcommand; `new-plugin` carries the skeletons of templates/.
include(GridFuseEmbed)
set(_templates
  CMakeLists.txt.in
  fusion/plugin.hpp.in fusion/plugin.cpp.in fusion/plugin_test.cpp.in fusion/README.md.in
  logical_sensor/plugin.hpp.in logical_sensor/plugin.cpp.in logical_sensor/plugin_test.cpp.in
  logical_sensor/README.md.in
  driver/plugin.hpp.in driver/plugin.cpp.in driver/plugin_test.cpp.in driver/README.md.in
  sink/plugin.hpp.in sink/plugin.cpp.in sink/plugin_test.cpp.in sink/README.md.in)
gridfuse_embed_files(${CMAKE_CURRENT_BINARY_DIR}/templates.cpp NAMESPACE gridfuse::cli::templates
                     BASE ${CMAKE_CURRENT_SOURCE_DIR}/templates FILES ${_templates})

add_executable(gridfuse main.cpp common.cpp output.cpp run.cpp validate.cpp plugins.cpp evaluate.cpp
               truth.cpp score.cpp stats.cpp new_plugin.cpp distributed.cpp ${CMAKE_CURRENT_BINARY_DIR}/templates.cpp)
target_include_directories(gridfuse PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gridfuse PRIVATE GRIDFUSE_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}")
target_link_libraries(gridfuse PRIVATE gridfuse::core gridfuse::report CLI11::CLI11
                                       nlohmann_json::nlohmann_json)
gridfuse_set_warnings(gridfuse)
set_target_properties(gridfuse PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS gridfuse EXPORT GridFuseTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The skeletons compile and pass their tests in every build (as plugins of this tree); the SDK
# test builds them again from an installed package (scripts/sdk-test.sh).
if(GRIDFUSE_BUILD_TESTS)
  foreach(kind fusion logical_sensor driver sink)
    set(NAME template_${kind})
    string(REPLACE "_" ";" _parts ${NAME})
    set(CLASS "")
    foreach(p ${_parts})
      string(SUBSTRING ${p} 0 1 _first)
      string(TOUPPER ${_first} _first)
      string(SUBSTRING ${p} 1 -1 _rest)
      string(APPEND CLASS ${_first}${_rest})
    endforeach()
    set(PREFIX "<prefix>")
    set(_dir ${CMAKE_CURRENT_BINARY_DIR}/skeletons/${NAME})
    configure_file(templates/${kind}/plugin.hpp.in ${_dir}/src/${NAME}.hpp @ONLY)
    configure_file(templates/${kind}/plugin.cpp.in ${_dir}/src/${NAME}.cpp @ONLY)
    configure_file(templates/${kind}/plugin_test.cpp.in ${_dir}/test/${NAME}_test.cpp @ONLY)
    gridfuse_add_plugin(${NAME} SOURCES ${_dir}/src/${NAME}.cpp NO_INSTALL
                        OUTPUT_DIR ${CMAKE_BINARY_DIR}/skeleton_plugins)
    add_executable(${NAME}_tests ${_dir}/test/${NAME}_test.cpp)
    target_link_libraries(${NAME}_tests PRIVATE ${NAME}_obj GTest::gtest_main)
    target_include_directories(${NAME}_tests PRIVATE ${_dir}/src)
    gtest_discover_tests(${NAME}_tests)
  endforeach()
endif()
