"""Benchmarks and workload generators (`make bench`)."""
