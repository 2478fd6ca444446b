# One test binary per node folder: utexgen_<folder>_tests.
# --- node tests (one block each) ---
# --- end node tests ---
