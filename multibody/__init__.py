"""Multibody models of the drop that replace the paper's ANSYS check: Exudyn and MuJoCo."""

from models import interrupts

interrupts.guard_start()  # first: a signal while a command starts is an interrupt (exit 130)

