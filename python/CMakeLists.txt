# The Python module: a `voxprm` package in the build tree (python/voxprm/__init__.py and the
# compiled _voxprm extension). PYTHONPATH=<build>/python makes `import voxprm` work.
# The interpreter must have NumPy: a python3 earlier on PATH (pyenv, a virtualenv) may not, while
# Debian's /usr/bin/python3 with python3-numpy does. Pass -DPython3_EXECUTABLE=... to choose.
if(NOT Python3_EXECUTABLE)
  find_program(VOXPRM_PATH_PYTHON3 python3)
  foreach(candidate IN ITEMS ${VOXPRM_PATH_PYTHON3} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET
                    ERROR_QUIET)
    if(rc EQUAL 0)
      set(Python3_EXECUTABLE ${candidate} CACHE FILEPATH "Python interpreter of the module")
      break()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "voxprm: Python module OFF (no Python 3 interpreter with development files)")
  return()
endif()
# After Python3, so that pybind11 uses that interpreter (FindPython mode).
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "voxprm: Python module OFF (pybind11 not found)")
  return()
endif()
message(STATUS "voxprm: Python module ON (${Python3_EXECUTABLE})")

# One source a topic (src/bindings.h); src/module.cpp is the PYBIND11_MODULE.
pybind11_add_module(_voxprm MODULE NO_EXTRAS
  src/module.cpp src/convert.cpp src/problem.cpp src/voxel_map.cpp src/plan.cpp src/validate.cpp
  src/roadmap.cpp)
target_link_libraries(_voxprm PRIVATE voxprm::problem voxprm_warnings)
target_compile_definitions(_voxprm PRIVATE VOXPRM_VERSION="${PROJECT_VERSION}")
set_target_properties(_voxprm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/voxprm)

# The package's pure-Python files, copied next to the extension.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/voxprm/*.py)
set(copied)
foreach(file IN LISTS package_files)
  get_filename_component(name ${file} NAME)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/voxprm/${name})
  add_custom_command(OUTPUT ${out} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${out}
                     DEPENDS ${file} COMMENT "Copying voxprm/${name}")
  list(APPEND copied ${out})
endforeach()
add_custom_target(voxprm_python ALL DEPENDS _voxprm ${copied})

if(VOXPRM_BUILD_TESTS)
  # tests/python/test_*.py with pytest (Debian's python3-pytest), against the build tree's package.
  add_test(NAME voxprm_python_test
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # VOXPRM_CLI: the voxprm binary, for the tests that draw a real bench's runs.csv.
  set(cli_env)
  if(TARGET voxprm)
    set(cli_env ";VOXPRM_CLI=$<TARGET_FILE:voxprm>")
  endif()
  set_tests_properties(voxprm_python_test PROPERTIES
    ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg${cli_env}"
    LABELS python)
endif()
