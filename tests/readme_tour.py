#!/usr/bin/python3
"""The README's five-minute tour is true: every command in it runs, and prints what it shows.

Usage: readme_tour.py MAMBOSIM SOURCE_DIR BUILD_DIR WORK_DIR

Between `<!-- tour:begin -->` and `<!-- tour:end -->` every ```sh block is run, in order, by bash
(-e, -o pipefail) in WORK_DIR, a fresh directory holding links to the source tree's scenarios,
configs, scripts and tests, a copy of examples and a link to this build (build/release), with
`mambosim` on PATH: as a user who cloned the repository and ran scripts/demo would type them. Each
```text block that follows a command block is what that block printed: every line of it must appear
in that output (a line ending in " ..." is a prefix; "..." alone and lines with a wall time, which
differs on every machine, are skipped). And every relative link of the README names a file of the
repository.
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path


def blocks(text):
    """(language, body) of each fenced block in text, in order."""
    return [(m.group(1), m.group(2)) for m in re.finditer(r"^```(\w*)\n(.*?)^```\s*$", text, re.S | re.M)]


def main():
    mambosim, source, build, work = (Path(a).resolve() for a in sys.argv[1:5])
    readme = (source / "README.md").read_text()
    errors = []

    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", readme):
        if re.match(r"^[a-z]+:", target):
            continue
        if not (source / target).exists():
            errors.append(f"README links to {target}, which does not exist")

    begin, end = readme.find("<!-- tour:begin -->"), readme.find("<!-- tour:end -->")
    if begin < 0 or end < begin:
        sys.exit("README.md has no <!-- tour:begin --> ... <!-- tour:end --> section")
    tour = blocks(readme[begin:end])
    commands = [b for lang, b in tour if lang == "sh"]
    if len(commands) < 5:
        sys.exit(f"the tour has {len(commands)} command blocks; expected run, view/plot, compare, sweep, stats ...")

    shutil.rmtree(work, ignore_errors=True)
    (work / "build").mkdir(parents=True)
    for d in ("scenarios", "configs", "scripts", "tests"):
        (work / d).symlink_to(source / d)
    # A copy, not a link: the tour builds the example plugins into examples/plugins/build.
    shutil.copytree(source / "examples", work / "examples", ignore=shutil.ignore_patterns("build", "__pycache__"))
    (work / "build" / "release").symlink_to(build)
    env = dict(os.environ, PATH=f"{mambosim.parent}:{os.environ['PATH']}")

    output = None
    ran = 0
    for lang, body in tour:
        if lang == "sh":
            print(f"$ {body.strip()}", flush=True)
            r = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", body], cwd=work, env=env,
                               capture_output=True, text=True)
            print(r.stdout + r.stderr, flush=True)
            ran += 1
            if r.returncode != 0:
                errors.append(f"tour block {ran} exited {r.returncode}:\n{body}\n{r.stderr}")
            output = r.stdout
        elif lang == "text" and output is not None:
            for line in body.splitlines():
                if line.strip() in ("", "...") or re.search(r"\d ms \(", line):
                    continue
                want = line[:-4] if line.endswith(" ...") else line
                if want not in output:
                    errors.append(f"tour block {ran} does not print the README's line:\n  {line}")
    for e in errors:
        print(f"FAIL: {e}", file=sys.stderr)
    if errors:
        return 1
    print(f"README tour: {ran} command blocks ran and printed what the README shows")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
