"""Benchmarks: `grasp-nodes bench NAME [--quick]`.

Each benchmark is a module ``grasp_nodes.bench.<name>`` with a function
``run(quick: bool) -> dict`` returning flat, self-explaining keys (``median_ms``, ``gsr``...).
The dispatcher adds machine information and writes ``benchmarks/results/<name>.json``.
"""
from __future__ import annotations

import importlib
import json
import os
import platform
import time

from ..paths import results_dir

#: Modules of this package that are not benchmarks (no ``run``): shared definitions.
NOT_BENCHMARKS = frozenset({"tasks"})


def _available() -> tuple[str, ...]:
    import pkgutil
    return tuple(sorted(m.name for m in pkgutil.iter_modules(__path__)
                        if not m.name.startswith("_") and m.name not in NOT_BENCHMARKS))


BENCHMARKS = _available()


def machine_info() -> dict:
    return {
        "machine": platform.machine(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
    }


def run_benchmark(name: str, quick: bool = False, out_dir=None, **options) -> dict:
    """Run benchmark ``name`` (``options`` go to its ``run``: ``single_only`` for paper) and
    write its results file."""
    if name not in BENCHMARKS:
        raise ValueError(f"unknown benchmark {name!r}; known: {', '.join(BENCHMARKS)}")
    mod = importlib.import_module(f"{__name__}.{name}")
    t0 = time.perf_counter()
    result = mod.run(quick=quick, **options)
    result = {"benchmark": name, "quick": quick, **result,
              "wall_s": round(time.perf_counter() - t0, 2),
              "date": time.strftime("%Y-%m-%d"), **machine_info()}
    out = (out_dir or results_dir())
    out.mkdir(parents=True, exist_ok=True)
    suffix = "_quick" if quick else ""
    with open(out / f"{name}{suffix}.json", "w", encoding="utf-8") as fh:
        json.dump(result, fh, indent=2, sort_keys=False)
        fh.write("\n")
    return result
