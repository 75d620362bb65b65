# libFuzzer targets (clang only): fuzz/<name>.cpp -> voxprm_fuzz_<name>, seeds in corpus/<name>/.
# Added by the root CMakeLists.txt when VOXPRM_BUILD_FUZZ=ON and the compiler is clang.
# The targets link -fsanitize=fuzzer (libFuzzer's main). For coverage-guided search inside the
# library, configure the whole build with VOXPRM_SANITIZE=address,undefined,fuzzer-no-link so
# the layers are instrumented too (scripts/fuzz.sh does).
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS fuzz_sources)
  get_filename_component(name ${src} NAME_WE)
  set(target voxprm_fuzz_${name})
  add_executable(${target} ${src})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  # problem brings every layer the targets use (planning, voxel, geometry, core) transitively.
  target_link_libraries(${target} PRIVATE voxprm::problem voxprm_warnings)
endforeach()
# The sensor readers' targets (sensor_*.cpp) also link the sensor layer.
foreach(src IN LISTS fuzz_sources)
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^sensor_")
    target_link_libraries(voxprm_fuzz_${name} PRIVATE voxprm::sensor)
  endif()
endforeach()
