voxprm_add_layer(voxel
  SOURCES grid.cpp voxelize.cpp distance.cpp medial.cpp voxel_map.cpp
  PUBLIC_DEPS voxprm::geometry)
