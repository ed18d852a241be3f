# libgridfuse_report: presentation of what the core computes — pictures, summary.md, the
# evaluation report (Markdown, HTML, SVG plots). The CLI and other front ends link it; plugins
# never do.
add_library(gridfuse_report STATIC
  src/png.cpp
  src/figure.cpp
  src/html.cpp
  src/svg.cpp
  src/session_report.cpp
  src/evaluation_report.cpp)
add_library(gridfuse::report ALIAS gridfuse_report)
set_target_properties(gridfuse_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(gridfuse_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Pictures: libdeflate compresses them, libpng reads them back, cairo draws the axes, legend,
# scale bar and path over the cells.
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
target_link_libraries(gridfuse_report PUBLIC gridfuse::core PRIVATE PNG::PNG PkgConfig::CAIRO
                                                                   PkgConfig::DEFLATE)
gridfuse_set_warnings(gridfuse_report)

if(GRIDFUSE_BUILD_TESTS)
  add_executable(gridfuse_report_tests test/report_test.cpp)
  target_link_libraries(gridfuse_report_tests PRIVATE gridfuse::report GTest::gtest_main)
  gtest_discover_tests(gridfuse_report_tests)
endif()
