# Install rules: the layer libraries with their headers (voxprm_add_layer), the umbrella target,
# the CLI, the bundled problems, and the CMake package that find_package(voxprm CONFIG) reads.
# The package records what this build made: the layers built (the OMPL adapter only when OMPL
# was found), static or shared libraries, and the dependencies a consumer needs for them.
include(CMakePackageConfigHelpers)

set(VOXPRM_BUILT_LAYERS)
foreach(layer IN LISTS VOXPRM_LAYERS)
  if(TARGET voxprm_${layer})
    list(APPEND VOXPRM_BUILT_LAYERS ${layer})
  endif()
endforeach()

# voxprm::voxprm: every layer but the OMPL adapter, which is linked on its own (voxprm::ompl) so
# that what voxprm::voxprm brings is the same whether or not this build had OMPL.
add_library(voxprm_umbrella INTERFACE)
add_library(voxprm::voxprm ALIAS voxprm_umbrella)
set_target_properties(voxprm_umbrella PROPERTIES EXPORT_NAME voxprm)
foreach(layer IN LISTS VOXPRM_BUILT_LAYERS)
  if(NOT layer STREQUAL "ompl")
    target_link_libraries(voxprm_umbrella INTERFACE voxprm_${layer})
  endif()
endforeach()
install(TARGETS voxprm_umbrella EXPORT voxprmTargets)
install(TARGETS voxprm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The bundled OMPL.app problems (cfgs, meshes, reference paths), their README and LICENSE:
# <prefix>/share/voxprm/omplapp, which the package gives as voxprm_DATA_DIR.
set(VOXPRM_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/voxprm)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/omplapp DESTINATION ${VOXPRM_DATA_INSTALL_DIR})

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/voxprm)
install(EXPORT voxprmTargets NAMESPACE voxprm:: DESTINATION ${config_dir})

# The values cmake/voxprmConfig.cmake.in is configured with.
get_property(VOXPRM_CONFIG_DEPENDENCIES GLOBAL PROPERTY VOXPRM_CONFIG_DEPENDENCIES)
set(VOXPRM_CONFIG_OMPL OFF)
if(TARGET voxprm_ompl)
  set(VOXPRM_CONFIG_OMPL ON)
endif()
set(VOXPRM_CONFIG_SHARED OFF)
if(BUILD_SHARED_LIBS)
  set(VOXPRM_CONFIG_SHARED ON)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/voxprmConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/voxprmConfig.cmake
                              INSTALL_DESTINATION ${config_dir}
                              PATH_VARS VOXPRM_DATA_INSTALL_DIR)
# 0.x: a minor version may change the interface, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/voxprmConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/voxprmConfig.cmake
              ${PROJECT_BINARY_DIR}/voxprmConfigVersion.cmake
        DESTINATION ${config_dir})
