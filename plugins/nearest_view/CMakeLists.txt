utexgen_add_plugin(nearest_view SOURCES plugin.cpp nearest_view.cpp LIBS Eigen3::Eigen)
