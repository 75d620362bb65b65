voxprm_add_layer(ompl
  SOURCES ompl_adapter.cpp
  PUBLIC_DEPS voxprm::planning)
# OMPL 1.5's CMake config sets variables (OMPL_LIBRARIES, OMPL_INCLUDE_DIRS), no target. In the
# build tree they are used as they are; the installed package's config finds OMPL again and
# wraps the same variables in the imported target voxprm::ompl_upstream (cmake/install.cmake),
# so that no path of this machine is written into the exported targets.
# OMPL's headers are not -Wpedantic clean: include them as system headers.
target_link_libraries(voxprm_ompl PUBLIC "$<BUILD_INTERFACE:${OMPL_LIBRARIES}>"
                      $<INSTALL_INTERFACE:voxprm::ompl_upstream>)
target_include_directories(voxprm_ompl SYSTEM PUBLIC $<BUILD_INTERFACE:${OMPL_INCLUDE_DIR}>)
voxprm_export_dependency(ompl)
