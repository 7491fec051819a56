"""Multibody models of the drop that replace the paper's ANSYS check: Exudyn and MuJoCo."""
