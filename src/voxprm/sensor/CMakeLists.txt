# Sensor input: point clouds, trajectories, prior maps, and the LIDAR simulator.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
voxprm_add_layer(sensor
  SOURCES ${sources}
  PUBLIC_DEPS voxprm::geometry voxprm::voxel)
# OctoMap reads the prior maps (.bt, .ot); liblzf unpacks PCL's binary_compressed PCD data.
# GLOBAL: the sensor tests write their OctoMap and compressed PCD files with the same libraries.
find_package(octomap REQUIRED GLOBAL)
find_package(liblzf REQUIRED GLOBAL)
target_link_libraries(voxprm_sensor PRIVATE octomap liblzf::liblzf)
