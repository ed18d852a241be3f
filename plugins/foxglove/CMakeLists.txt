gridfuse_add_plugin(gridfuse_foxglove
  SOURCES src/foxglove_sink.cpp src/server.cpp src/ros1_messages.cpp
  LIBRARIES Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
gridfuse_add_plugin_test(gridfuse_foxglove SOURCES test/foxglove_test.cpp)
