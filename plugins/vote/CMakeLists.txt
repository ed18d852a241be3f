gridfuse_add_plugin(gridfuse_vote SOURCES src/vote.cpp)
gridfuse_add_plugin_test(gridfuse_vote SOURCES test/vote_test.cpp)
