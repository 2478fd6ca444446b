# Bake: charts, atlas packing, texel sampling, OBJ/MTL, PNG pages, binary glTF, per-face sidecar.
utexgen_node_library(utexgen_node_bake
  bake_tile.cpp
  cell_delivery.cpp
  chart.cpp
  chart_footprint.cpp
  chart_sampler.cpp
  faces_sidecar.cpp
  fill_chart.cpp
  glb_writer.cpp
  obj_writer.cpp
  padding_edges.cpp
  register.cpp
  surface_colour.cpp
  tile_layout.cpp
  tile_staging.cpp
  unseen_fill.cpp
)
target_link_libraries(utexgen_node_bake PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
