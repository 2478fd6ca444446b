add_library(utexgen_eval INTERFACE)
