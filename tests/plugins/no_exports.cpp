// Contract test: an ordinary shared library that is not a GridFuse plugin.
extern "C" __attribute__((visibility("default"))) int not_a_plugin() { return 42; }
