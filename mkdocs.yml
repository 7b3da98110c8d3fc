# The documentation site: `mkdocs build --strict` (Debian's mkdocs) writes it to site/ (or -d DIR);
# ctest's docs_site runs exactly that, so a broken link or a page missing from nav fails the suite.
site_name: mambosim
site_description: A closed-loop flight simulator of the Parrot Mambo minidrone for controller research
docs_dir: docs
site_dir: site
theme:
  name: mkdocs
  navigation_depth: 3
markdown_extensions:
  - tables
  - toc:
      permalink: true
nav:
  - Home: index.md
  - "The paper, reproduced": paper.md
  - Using mambosim:
      - Command line: cli.md
      - Configuration: configuration.md
      - "Hardware-like plant": hardware-like.md
      - "Against a real flight": hardware.md
      - Outputs and metrics: outputs.md
      - "Time series columns": timeseries-columns.md
      - "Sweeps, statistics, tuning": sweeps.md
      - Studies: studies.md
      - "Baselines and the comparison table": baselines.md
      - On a cluster: cluster.md
      - "Figures and the 3-D viewer": figures.md
  - APIs:
      - Python: python.md
      - "C++": cpp-api.md
      - "Stepping, command levels, VecSimulator": stepping.md
      - "Your own controller (plugins)": plugins.md
  - Development:
      - Design: design.md
      - Contributing: contributing.md
      - Tests: testing.md
      - Performance: performance.md
      - Changelog: changelog.md
