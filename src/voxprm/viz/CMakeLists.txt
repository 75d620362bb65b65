voxprm_add_layer(viz
  SOURCES npy.cpp slice_png.cpp canvas.cpp plot.cpp
  PUBLIC_DEPS voxprm::voxel
  PRIVATE_DEPS PNG::PNG)
