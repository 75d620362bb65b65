# A project outside voxprm's tree that uses an installed voxprm, as a user's would:
#   cmake -S tests/install_consumer -B <dir> -DCMAKE_PREFIX_PATH=<voxprm's install prefix>
# scripts/install_test.sh installs voxprm into a temporary prefix, builds this and runs it.
cmake_minimum_required(VERSION 3.25)
project(voxprm_install_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(voxprm 0.1 CONFIG REQUIRED COMPONENTS core voxel problem)
message(STATUS "voxprm ${voxprm_VERSION} from ${voxprm_DIR}: layers ${voxprm_LAYERS}, "
               "shared ${voxprm_SHARED_LIBS}")
# voxprm's own warning flags: its installed headers must be clean under them.
add_compile_options(-Wall -Wextra -Wpedantic -Werror)

# Loads a bundled problem, voxelizes its world, plans and re-checks the path (the umbrella).
add_executable(plan_problem plan_problem.cpp)
target_link_libraries(plan_problem PRIVATE voxprm::voxprm)
# The installed problems, its default input.
target_compile_definitions(plan_problem PRIVATE "VOXPRM_DATA_DIR=\"${voxprm_DATA_DIR}\"")

# One layer alone: a world built in code, voxelized with voxprm::voxel and what it brings.
add_executable(voxel_box voxel_box.cpp)
target_link_libraries(voxel_box PRIVATE voxprm::voxel)

# Every installed header in one translation unit, the OMPL adapter's when it was installed:
# each one's includes are found through the targets' usage requirements.
set(all_headers ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
set(includes "")
foreach(layer IN LISTS voxprm_LAYERS)
  # Each layer target's header file set: its files, under the installed include folder.
  get_target_property(base voxprm::${layer} HEADER_DIRS)
  get_target_property(headers voxprm::${layer} HEADER_SET)
  if(NOT headers)
    message(FATAL_ERROR "voxprm::${layer} has no installed headers")
  endif()
  foreach(header IN LISTS headers)
    file(RELATIVE_PATH header ${base} ${header})
    string(APPEND includes "#include \"${header}\"\n")
  endforeach()
endforeach()
file(CONFIGURE OUTPUT ${all_headers} CONTENT "${includes}int main() { return 0; }\n")
add_executable(all_headers ${all_headers})
target_link_libraries(all_headers PRIVATE voxprm::voxprm)
if(TARGET voxprm::ompl)
  target_link_libraries(all_headers PRIVATE voxprm::ompl)
endif()
