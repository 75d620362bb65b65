voxprm_add_layer(voxel
  SOURCES grid.cpp voxelize.cpp distance.cpp medial.cpp voxel_field.cpp voxel_map.cpp
          incremental_edt.cpp rolling_map.cpp
  PUBLIC_DEPS voxprm::geometry)
# The distance passes take square roots of values that are never negative; without errno the
# compiler vectorizes them.
set_source_files_properties(distance.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
