include(GoogleTest)
# One gtest executable per layer: tests/<layer>/*_test.cpp -> voxprm_<layer>_test.
# Tests read data only from this repository's data/ (VOXPRM_DATA_DIR).
foreach(layer IN LISTS VOXPRM_LAYERS ITEMS cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  set(target voxprm_${layer}_test)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE GTest::gtest_main GTest::gmock voxprm_warnings)
  foreach(dep IN LISTS VOXPRM_LAYERS)
    if(TARGET voxprm_${dep})
      target_link_libraries(${target} PRIVATE voxprm::${dep})
    endif()
  endforeach()
  target_compile_definitions(${target} PRIVATE
    VOXPRM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    VOXPRM_CLI_PATH="$<TARGET_FILE:voxprm>")
  if(layer STREQUAL "cli")
    add_dependencies(${target} voxprm)  # CLI tests run the binary: keep it current
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endforeach()

# The sensor tests write their OctoMap files with OctoMap and their compressed PCD data with
# liblzf (both found, GLOBAL, by src/voxprm/sensor).
if(TARGET voxprm_sensor_test)
  target_link_libraries(voxprm_sensor_test PRIVATE octomap liblzf::liblzf)
endif()
# tests/cli/map_cli_test.cpp writes a prior map with OctoMap.
if(TARGET voxprm_cli_test)
  target_link_libraries(voxprm_cli_test PRIVATE octomap)
endif()
