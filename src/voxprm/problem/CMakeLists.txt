voxprm_add_layer(problem
  SOURCES problem.cpp planning_setup.cpp roadmap_file.cpp queries_file.cpp
  PUBLIC_DEPS voxprm::geometry voxprm::planning)
