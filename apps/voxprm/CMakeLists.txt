# The CLI: main.cpp plus one cmd_<name>.cpp per subcommand (each registers itself).
file(GLOB VOXPRM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(voxprm ${VOXPRM_CLI_SOURCES})
target_link_libraries(voxprm PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json voxprm_warnings)
foreach(layer IN LISTS VOXPRM_LAYERS)
  if(TARGET voxprm_${layer})
    target_link_libraries(voxprm PRIVATE voxprm::${layer})
  endif()
endforeach()
