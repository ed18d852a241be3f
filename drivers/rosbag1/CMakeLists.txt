# ROS 1 bags through Debian's librosbag-storage-dev (whose headers pull in ROS 2 pluginlib,
# class_loader, rcpputils and ament_index_cpp headers). Built only when they are installed.
find_path(GRIDFUSE_ROSBAG_INCLUDE rosbag/bag.h)
find_path(GRIDFUSE_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(GRIDFUSE_CLASS_LOADER_INCLUDE class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(GRIDFUSE_RCPPUTILS_INCLUDE rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(GRIDFUSE_RCUTILS_INCLUDE rcutils/types.h PATH_SUFFIXES rcutils)
find_path(GRIDFUSE_AMENT_INCLUDE ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
find_library(GRIDFUSE_ROSBAG_LIB rosbag_storage)
set(_libs rosbag_storage roscpp_serialization rostime cpp_common console_bridge boost_filesystem class_loader)
if(GRIDFUSE_ROSBAG_INCLUDE AND GRIDFUSE_PLUGINLIB_INCLUDE AND GRIDFUSE_CLASS_LOADER_INCLUDE AND
   GRIDFUSE_RCPPUTILS_INCLUDE AND GRIDFUSE_AMENT_INCLUDE AND GRIDFUSE_ROSBAG_LIB)
  gridfuse_add_plugin(gridfuse_rosbag1 SOURCES src/rosbag1.cpp src/bag_check.cpp LIBRARIES ${_libs})
  target_include_directories(gridfuse_rosbag1_obj PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../common)
  target_include_directories(gridfuse_rosbag1_obj SYSTEM PRIVATE ${GRIDFUSE_PLUGINLIB_INCLUDE}
    ${GRIDFUSE_CLASS_LOADER_INCLUDE} ${GRIDFUSE_RCPPUTILS_INCLUDE} ${GRIDFUSE_RCUTILS_INCLUDE} ${GRIDFUSE_AMENT_INCLUDE})
  target_compile_options(gridfuse_rosbag1_obj PRIVATE -Wno-shadow -Wno-conversion -Wno-pedantic)
  gridfuse_add_plugin_test(gridfuse_rosbag1 SOURCES test/rosbag1_test.cpp
                           DEFINITIONS GRIDFUSE_DATASETS="${GRIDFUSE_TEST_DATA_DIR}")
else()
  message(STATUS "librosbag-storage-dev (and its ROS 2 header dependencies) not found: rosbag1 driver not built")
endif()
