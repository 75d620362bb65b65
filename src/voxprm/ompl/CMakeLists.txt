voxprm_add_layer(ompl
  SOURCES ompl_adapter.cpp
  PUBLIC_DEPS voxprm::sampling ${OMPL_LIBRARIES})
# OMPL's headers are not -Wpedantic clean: include them as system headers.
target_include_directories(voxprm_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIR})
