"""The research record: the investigations behind the shipped settings and the benchmark (see README.md)."""
