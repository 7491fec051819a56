"""Comparison of the analytic method with the multibody models, and the audit report."""

from models import interrupts

interrupts.guard_start()  # first: a signal while a command starts is an interrupt (exit 130)

