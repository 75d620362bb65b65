voxprm_add_layer(core
  SOURCES error.cpp checks.cpp rng.cpp memory.cpp progress.cpp file_io.cpp se3.cpp
  benchmark_log.cpp
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads)
