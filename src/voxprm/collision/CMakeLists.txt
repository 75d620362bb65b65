voxprm_add_layer(collision
  SOURCES collision_checker.cpp path_check.cpp
  PUBLIC_DEPS voxprm::geometry
  PRIVATE_DEPS fcl)
