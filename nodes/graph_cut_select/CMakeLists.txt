utexgen_node_library(utexgen_node_graph_cut_select
  alpha_expansion.cpp
  face_adjacency.cpp
  icm.cpp
  select_nodes.cpp
  selection_problem.cpp
)
