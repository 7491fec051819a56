"""--study deck: a parameter file's own deck in 3D."""
