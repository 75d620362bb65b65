voxprm_add_layer(collision
  SOURCES collision_checker.cpp mesh_checker.cpp certified_checker.cpp path_check.cpp clearance_certifier.cpp
  PUBLIC_DEPS voxprm::voxel
  PRIVATE_DEPS fcl)
