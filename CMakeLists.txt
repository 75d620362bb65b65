cmake_minimum_required(VERSION 3.25)
project(voxprm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The layer libraries are static unless BUILD_SHARED_LIBS is ON. The static ones are also linked
# into the Python extension (a shared object), hence position-independent code.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
if(BUILD_SHARED_LIBS)
  # The installed CLI finds the installed layer libraries beside it.
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VOXPRM_WERROR "Treat warnings as errors" OFF)
option(VOXPRM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VOXPRM_BUILD_BENCH "Build the micro-benchmarks" ON)
option(VOXPRM_WITH_OMPL "Build the OMPL adapter and baseline when OMPL is found" ON)
option(VOXPRM_BUILD_PYTHON "Build the Python module (python/) when pybind11 is found" ON)
set(VOXPRM_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined or thread")
option(VOXPRM_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

add_library(voxprm_warnings INTERFACE)
target_compile_options(voxprm_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${VOXPRM_WERROR}>:-Werror>)
if(VOXPRM_SANITIZE)
  add_compile_options(-fsanitize=${VOXPRM_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${VOXPRM_SANITIZE})
endif()

# voxprm_export_dependency(<find_dependency arguments>... [LINK_ONLY]): what the installed
# package's config (cmake/voxprmConfig.cmake.in) finds for a consumer. LINK_ONLY: a layer's
# PRIVATE library, which a consumer links only when the layers are static.
function(voxprm_export_dependency)
  cmake_parse_arguments(D "LINK_ONLY" "" "" ${ARGN})
  if(D_LINK_ONLY AND BUILD_SHARED_LIBS)
    return()
  endif()
  string(JOIN " " args ${D_UNPARSED_ARGUMENTS})
  set_property(GLOBAL APPEND_STRING PROPERTY VOXPRM_CONFIG_DEPENDENCIES
               "find_dependency(${args})\n")
endfunction()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(fcl REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype)  # viz: the PNG plots' text
if(NOT Freetype_FOUND)
  message(FATAL_ERROR "FreeType not found (the viz layer renders the PNG plots' text with it): "
                      "install Debian's libfreetype-dev")
endif()
voxprm_export_dependency(Threads)
voxprm_export_dependency(Eigen3 3.4 NO_MODULE)  # core/types.h and others include Eigen
voxprm_export_dependency(assimp LINK_ONLY)      # geometry: mesh files
voxprm_export_dependency(fcl LINK_ONLY)         # collision
voxprm_export_dependency(PNG LINK_ONLY)         # viz
voxprm_export_dependency(Freetype LINK_ONLY)    # viz: the plots' text
# CLI11 (the CLI) and nlohmann_json (header-only, the CLI and scene) are not needed by consumers.
if(VOXPRM_WITH_OMPL)
  find_package(ompl QUIET)
endif()
set(VOXPRM_HAVE_OMPL OFF)
if(VOXPRM_WITH_OMPL AND ompl_FOUND)
  set(VOXPRM_HAVE_OMPL ON)
endif()
message(STATUS "voxprm: OMPL adapter ${VOXPRM_HAVE_OMPL}")
# MPI (Open MPI's libopenmpi-dev): `voxprm bench` under mpirun shares a sweep's runs among the
# ranks (apps/voxprm/bench_mpi.cpp). ON by default when MPI's C++ bindings are found.
find_package(MPI QUIET COMPONENTS CXX)
if(MPI_CXX_FOUND)
  option(VOXPRM_MPI "Build voxprm bench's MPI sweeps (found: ${MPI_CXX_LIBRARY_VERSION_STRING})" ON)
else()
  option(VOXPRM_MPI "Build voxprm bench's MPI sweeps (MPI not found)" OFF)
endif()
if(VOXPRM_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "VOXPRM_MPI=ON but find_package(MPI COMPONENTS CXX) found no MPI: install "
                      "libopenmpi-dev, or pass -DVOXPRM_MPI=OFF")
endif()
if(VOXPRM_MPI)
  message(STATUS "voxprm: MPI sweeps ON (${MPIEXEC_EXECUTABLE})")
else()
  if(MPI_CXX_FOUND)
    set(why "VOXPRM_MPI=OFF")
  else()
    set(why "no MPI found")
  endif()
  message(STATUS "voxprm: MPI sweeps OFF (${why}; bench refuses to run under mpirun)")
endif()

# voxprm_add_layer(name SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...): one library target per
# layer folder. Its headers (the folder's *.h) are installed under include/voxprm/<name>/, the library as
# voxprm::<name> of the installed package.
function(voxprm_add_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(voxprm_${name} ${L_SOURCES})
  add_library(voxprm::${name} ALIAS voxprm_${name})
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  # The file set puts src/ on the include path in the build tree, include/ once installed.
  target_sources(voxprm_${name} PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/src
                 FILES ${headers})
  target_link_libraries(voxprm_${name} PUBLIC ${L_PUBLIC_DEPS} PRIVATE ${L_PRIVATE_DEPS}
                        $<BUILD_INTERFACE:voxprm_warnings>)
  # A shared library's soname changes with the minor version while at 0.x.
  set_target_properties(voxprm_${name} PROPERTIES EXPORT_NAME ${name} VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  install(TARGETS voxprm_${name} EXPORT voxprmTargets FILE_SET HEADERS)
endfunction()

# Layers from the ground up; each may link only the ones before it.
set(VOXPRM_LAYERS core geometry voxel sensor collision sampling planning problem viz scene)
if(VOXPRM_HAVE_OMPL)
  list(APPEND VOXPRM_LAYERS ompl)
endif()
foreach(layer IN LISTS VOXPRM_LAYERS)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/voxprm/${layer}/CMakeLists.txt)
    add_subdirectory(src/voxprm/${layer})
  endif()
endforeach()
add_subdirectory(apps/voxprm)
include(cmake/install.cmake)

if(VOXPRM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(VOXPRM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(VOXPRM_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(fuzz)
endif()
if(VOXPRM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# scripts/install_test.sh: `cmake --install` used by tests/install_consumer, and `pip install .`
# used by the Python tests, each from outside the tree (label "install"; skipped, exit 77, in a
# sanitizer build or, pip, without the Python module). Alone (RUN_SERIAL): each compiles.
if(VOXPRM_BUILD_TESTS)
  foreach(part IN ITEMS cmake pip)
    add_test(NAME install.${part} COMMAND ${PROJECT_SOURCE_DIR}/scripts/install_test.sh ${part})
    set_tests_properties(install.${part} PROPERTIES
      LABELS install SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 1200
      ENVIRONMENT VOXPRM_BUILD=${PROJECT_BINARY_DIR})
  endforeach()
endif()
