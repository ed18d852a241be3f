# The only target that links OpenCV: the core stays free of it.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc)
gridfuse_add_plugin(gridfuse_camera_blobs SOURCES src/camera_blobs.cpp LIBRARIES opencv_core opencv_imgproc)
gridfuse_add_plugin_test(gridfuse_camera_blobs SOURCES test/camera_blobs_test.cpp)
