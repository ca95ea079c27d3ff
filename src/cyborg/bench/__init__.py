"""Benchmarks: every figure of the project behind `cyborg bench`.

A part adds figures with the `benchmark` decorator in a module listed in
`cyborg.bench.registry.BENCH_MODULES`; `cyborg bench [AREA ...] [--json] [--quick]`
runs them and prints one `{"name", "value", "unit"}` object per line with --json.
"""

from cyborg.bench.registry import Figure, benchmark

__all__ = ["Figure", "benchmark"]
