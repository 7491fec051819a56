"""The test-plan study (--study test-plan): the bump-height window and what a test identifies."""
