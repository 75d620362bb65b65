# Micro-benchmarks (Google Benchmark) and benchmark drivers: bench/<name>.cpp -> voxprm_bench_<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(voxprm_bench_${name} ${src})
  target_link_libraries(voxprm_bench_${name} PRIVATE benchmark::benchmark voxprm_warnings)
  foreach(dep IN LISTS VOXPRM_LAYERS)
    if(TARGET voxprm_${dep})
      target_link_libraries(voxprm_bench_${name} PRIVATE voxprm::${dep})
    endif()
  endforeach()
  target_compile_definitions(voxprm_bench_${name} PRIVATE VOXPRM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()

# Baseline programs bench/ompl_*.cpp also link OMPL. Only libompl itself: its Boost dependencies
# come in as its own shared-library dependencies (the package's OMPL_LIBRARIES also names
# libboost_serialization.so, a -dev symlink Debian does not install with libompl-dev).
if(VOXPRM_HAVE_OMPL)
  list(GET OMPL_LIBRARIES 0 voxprm_ompl_library)
  foreach(src IN LISTS bench_sources)
    get_filename_component(name ${src} NAME_WE)
    if(name MATCHES "^ompl_")
      target_include_directories(voxprm_bench_${name} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
      target_link_libraries(voxprm_bench_${name} PRIVATE ${voxprm_ompl_library})
    endif()
  endforeach()
endif()

# bench/edt/incremental_vs_dynamicedt3d.cpp: IncrementalEdt against DynamicEDT3D, built when
# Debian's libdynamicedt3d-dev is installed (it is not a dependency of voxprm).
find_package(dynamicEDT3D QUIET)
if(dynamicEDT3D_FOUND)
  add_executable(voxprm_bench_incremental_vs_dynamicedt3d edt/incremental_vs_dynamicedt3d.cpp)
  target_include_directories(voxprm_bench_incremental_vs_dynamicedt3d SYSTEM PRIVATE
                             ${DYNAMICEDT3D_INCLUDE_DIRS})
  target_link_libraries(voxprm_bench_incremental_vs_dynamicedt3d PRIVATE voxprm::voxel
                        ${DYNAMICEDT3D_LIBRARIES} voxprm_warnings)
endif()

# bench/edt/sensor_stream.cpp: the rolling map on a simulated LIDAR stream against a full
# recompute per scan, and against DynamicEDT3D when it is installed.
add_executable(voxprm_bench_sensor_stream edt/sensor_stream.cpp)
target_link_libraries(voxprm_bench_sensor_stream PRIVATE voxprm::voxel voxprm::sensor
                      voxprm::problem voxprm_warnings)
target_compile_definitions(voxprm_bench_sensor_stream PRIVATE
                           VOXPRM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
if(dynamicEDT3D_FOUND)
  target_include_directories(voxprm_bench_sensor_stream SYSTEM PRIVATE ${DYNAMICEDT3D_INCLUDE_DIRS})
  target_link_libraries(voxprm_bench_sensor_stream PRIVATE ${DYNAMICEDT3D_LIBRARIES})
  target_compile_definitions(voxprm_bench_sensor_stream PRIVATE VOXPRM_HAVE_DYNAMICEDT3D=1)
endif()
