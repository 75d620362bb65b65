voxprm_add_layer(geometry
  SOURCES mesh.cpp mesh_io.cpp robot_radii.cpp sphere_tree.cpp
  PUBLIC_DEPS voxprm::core
  PRIVATE_DEPS assimp::assimp)
