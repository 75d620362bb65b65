voxprm_add_layer(viz
  SOURCES npy.cpp slice_png.cpp
  PUBLIC_DEPS voxprm::voxel
  PRIVATE_DEPS PNG::PNG)
