# Contract-test plugins: built into their own folder, never installed.
set(_dir ${CMAKE_BINARY_DIR}/test_plugins)
foreach(p fake_driver fake_sensor fake_fusion fake_sink no_factory lifetime_probe)
  gridfuse_add_plugin(test_${p} SOURCES ${p}.cpp NO_INSTALL OUTPUT_DIR ${_dir})
endforeach()
target_compile_options(test_lifetime_probe_obj PRIVATE -fno-gnu-unique)
target_link_libraries(test_lifetime_probe PRIVATE ${CMAKE_DL_LIBS})

add_library(test_bad_version MODULE bad_version.cpp)
target_link_libraries(test_bad_version PRIVATE Boost::headers)
add_library(test_no_exports MODULE no_exports.cpp)
set_target_properties(test_bad_version test_no_exports PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_dir})
set(GRIDFUSE_TEST_PLUGIN_DIR ${_dir} PARENT_SCOPE)
set(GRIDFUSE_TEST_PLUGIN_TARGETS test_fake_driver test_fake_sensor test_fake_fusion test_fake_sink test_no_factory
    test_lifetime_probe test_bad_version test_no_exports PARENT_SCOPE)
