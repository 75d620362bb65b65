# Sensor input: point clouds, trajectories, prior maps, and the LIDAR simulator.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
voxprm_add_layer(sensor
  SOURCES ${sources}
  PUBLIC_DEPS voxprm::geometry voxprm::voxel)
# The LIDAR simulator casts its rays with Embree 3 (Debian's libembree-dev, installed by
# scripts/setup.sh; its embree-config.cmake brings in TBB). Only lidar_sim.cpp includes Embree.
find_package(embree 3 QUIET)
if(NOT embree_FOUND)
  message(FATAL_ERROR "voxprm: the sensor layer needs Embree 3 (Debian: apt-get install "
                      "libembree-dev, or run scripts/setup.sh)")
endif()
target_link_libraries(voxprm_sensor PRIVATE embree)
voxprm_export_dependency(embree 3 LINK_ONLY)
# OctoMap reads the prior maps (.bt, .ot); liblzf unpacks PCL's binary_compressed PCD data.
# GLOBAL: the sensor tests write their OctoMap and compressed PCD files with the same libraries.
find_package(octomap REQUIRED GLOBAL)
find_package(liblzf REQUIRED GLOBAL)
target_link_libraries(voxprm_sensor PRIVATE octomap liblzf::liblzf)
voxprm_export_dependency(octomap LINK_ONLY)
voxprm_export_dependency(liblzf LINK_ONLY)
