"""Comparison of the analytic method with the multibody models, and the audit report."""
