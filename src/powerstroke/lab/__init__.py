"""Lab experiments (issue 27)."""
