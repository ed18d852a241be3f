if(TARGET gridfuse_ros1_bridge)
  gridfuse_add_plugin(gridfuse_ros1_map SOURCES src/ros1_map_sink.cpp LIBRARIES gridfuse_ros1_bridge)
endif()
