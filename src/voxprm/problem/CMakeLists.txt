voxprm_add_layer(problem
  SOURCES problem.cpp
  PUBLIC_DEPS voxprm::geometry)
