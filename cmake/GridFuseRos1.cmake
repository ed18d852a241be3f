# ROS 1 (Noetic as Debian packages it: roscpp and the message headers, found with pkg-config since
# their CMake files need catkin). Defines gridfuse_ros1_bridge, the C++17 library behind which the
# ros1 driver and sink use roscpp (its generated headers do not compile under C++20), when found.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GRIDFUSE_ROS1 QUIET IMPORTED_TARGET GLOBAL roscpp nav_msgs sensor_msgs tf2_msgs)
endif()
if(GRIDFUSE_ROS1_FOUND)
  add_library(gridfuse_ros1_bridge STATIC ${PROJECT_SOURCE_DIR}/drivers/ros1/bridge/ros1_bridge.cpp)
  set_target_properties(gridfuse_ros1_bridge PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                        POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(gridfuse_ros1_bridge PUBLIC ${PROJECT_SOURCE_DIR}/drivers/ros1/bridge)
  target_link_libraries(gridfuse_ros1_bridge PRIVATE PkgConfig::GRIDFUSE_ROS1)
  message(STATUS "GridFuse: ROS 1 ${GRIDFUSE_ROS1_roscpp_VERSION} found: building the ros1 driver and sink")
else()
  message(STATUS "GridFuse: ROS 1 (libroscpp-dev, libnav-msgs-dev, libsensor-msgs-dev, "
                 "libtf2-msgs-dev) not found: the ros1 driver and sink are not built")
endif()
