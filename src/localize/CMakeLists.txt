gprmap_add_module(localize
  SOURCES ascan_descriptor.cpp descriptor_index.cpp descriptor_whitening.cpp localizer.cpp netvlad_model.cpp netvlad.cpp scan_describer.cpp
  PUBLIC_DEPS gprmap::core gprmap::tiles
  PRIVATE_DEPS gprmap::proc gprmap::nn faiss)
