voxprm_add_layer(sampling
  SOURCES uniform_sampler.cpp baseline_samplers.cpp voxel_sampler.cpp sampler_registry.cpp
  PUBLIC_DEPS voxprm::collision)
