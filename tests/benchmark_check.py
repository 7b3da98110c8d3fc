#!/usr/bin/python3
"""scripts/benchmark-suite against its committed output (docs/benchmark/) and the README.

Usage: benchmark_check.py MAMBOSIM SOURCE_DIR WORK_DIR

1. Re-flies a subset of the suite (hover, step_y, circle_yaw: every controller, one run each) and
   checks that its rows of benchmark.csv equal the committed docs/benchmark/benchmark.csv's byte for
   byte: the committed table is what the command writes with this build.
2. Checks that the README's block between the benchmark-suite markers is the table the command
   renders from the committed benchmark.csv, and that docs/benchmark/benchmark.md is too.
"""
import shutil
import subprocess
import sys
from pathlib import Path

SUBSET = ["hover", "step_y", "circle_yaw"]


def main():
    mambosim, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    script = source / "scripts" / "benchmark-suite"
    committed = source / "docs" / "benchmark" / "benchmark.csv"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    errors = []
    r = subprocess.run([sys.executable, str(script), "--mambosim", mambosim, "--out", str(work / "subset"),
                        "--only", ",".join(SUBSET)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"benchmark-suite --only: exit {r.returncode}\n{r.stderr}")
    lines = committed.read_text().splitlines()
    header, rows = lines[0], lines[1:]
    flown = (work / "subset" / "benchmark.csv").read_text().splitlines()
    if flown[0] != header:
        errors.append(f"header {flown[0]!r} != committed {header!r}")
    want = [row for row in rows if row.split(",")[0] in SUBSET]
    if flown[1:] != want:
        for got, exp in zip(flown[1:], want):
            if got != exp:
                errors.append(f"flown     {got}\ncommitted {exp}")
        if len(flown) - 1 != len(want):
            errors.append(f"{len(flown) - 1} rows flown, {len(want)} committed for {SUBSET}")
    # The README's block and benchmark.md from the committed CSV.
    readme = work / "README.md"
    text = (source / "README.md").read_text()
    readme.write_text(text)
    r = subprocess.run([sys.executable, str(script), "--render", str(committed), "--out", str(work / "render"),
                        "--readme", str(readme)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"benchmark-suite --render: exit {r.returncode}\n{r.stderr}")
    if readme.read_text() != text:
        errors.append("README.md's benchmark-suite block is not the table of docs/benchmark/benchmark.csv: run "
                      "scripts/benchmark-suite --render docs/benchmark/benchmark.csv --out docs/benchmark --readme README.md")
    if (work / "render" / "benchmark.md").read_text() != (source / "docs" / "benchmark" / "benchmark.md").read_text():
        errors.append("docs/benchmark/benchmark.md is not rendered from docs/benchmark/benchmark.csv")
    if errors:
        print("\n".join(errors))
        sys.exit(1)
    print(f"benchmark check: {len(want)} rows re-flown identical; README and benchmark.md match benchmark.csv")


if __name__ == "__main__":
    main()
