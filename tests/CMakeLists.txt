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

# Whether the CLI was built with MPI (tests/cli/launch_env_test.cpp: the refusal without it).
if(TARGET voxprm_cli_test)
  target_compile_definitions(voxprm_cli_test PRIVATE VOXPRM_TEST_MPI=$<BOOL:${VOXPRM_MPI}>)
endif()
# tests/mpi: `voxprm bench` under mpirun against one process, label mpi. Each test exits 77
# (skipped) when the build has no MPI or mpirun is missing.
add_executable(voxprm_mpi_test ${CMAKE_CURRENT_SOURCE_DIR}/mpi/bench_mpi_test.cpp)
target_link_libraries(voxprm_mpi_test PRIVATE GTest::gtest nlohmann_json::nlohmann_json
                      voxprm_warnings)
target_compile_definitions(voxprm_mpi_test PRIVATE
  VOXPRM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  VOXPRM_CLI_PATH="$<TARGET_FILE:voxprm>"
  VOXPRM_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  VOXPRM_TEST_MPI=$<BOOL:${VOXPRM_MPI}>)
add_dependencies(voxprm_mpi_test voxprm)
gtest_discover_tests(voxprm_mpi_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS mpi SKIP_RETURN_CODE 77 TIMEOUT 300)
