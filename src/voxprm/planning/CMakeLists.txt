voxprm_add_layer(planning
  SOURCES nearest_neighbors.cpp roadmap.cpp path_tools.cpp roadmap_builder.cpp roadmap_planner.cpp prm.cpp rrt_connect.cpp portfolio.cpp planner.cpp
  PUBLIC_DEPS voxprm::sampling)
