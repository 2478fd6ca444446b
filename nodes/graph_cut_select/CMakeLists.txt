add_library(utexgen_node_graph_cut_select STATIC
  alpha_expansion.cpp
  face_adjacency.cpp
  icm.cpp
  select_nodes.cpp
  selection_problem.cpp
)
target_link_libraries(utexgen_node_graph_cut_select PUBLIC utexgen_node_types)
