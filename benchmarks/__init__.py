"""Benchmarks and the main job (``make demo``). Run from the repository root: ``python -m benchmarks.<name>``."""
