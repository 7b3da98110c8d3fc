#!/usr/bin/env bash
# The documentation site builds without a warning: `mkdocs build --strict` (Debian's mkdocs) fails
# on a link to a page or image that does not exist or a nav entry naming a missing page; and every
# page in docs/ is in mkdocs.yml's nav (mkdocs only mentions the others). The site is left in
# WORK_DIR/site, where an index.html and one directory per page must exist.
#   docs_site.sh SOURCE_DIR WORK_DIR
set -euo pipefail
source_dir=$1 work=$2
if ! command -v mkdocs >/dev/null; then
  [ "${CI:-}" = "true" ] && { echo "docs_site: mkdocs is not installed (scripts/setup-deps installs it)" >&2; exit 1; }
  echo "docs_site: skipped: mkdocs is not installed (scripts/setup-deps installs it)"
  exit 77
fi
rm -rf "$work/site"
mkdir -p "$work"
mkdocs build --strict -f "$source_dir/mkdocs.yml" -d "$work/site" 2>&1
status=0
for page in "$source_dir"/docs/*.md; do
  name=$(basename "$page")
  if ! grep -Eq "^ *- (\"?[^:]*\"?: )?$name\$" "$source_dir/mkdocs.yml"; then
    echo "docs_site: docs/$name is not in mkdocs.yml's nav" >&2
    status=1
  fi
  if [ "$name" = index.md ]; then html="$work/site/index.html"; else html="$work/site/${name%.md}/index.html"; fi
  [ -f "$html" ] || { echo "docs_site: no $html for docs/$name" >&2; status=1; }
done
[ $status -eq 0 ] && echo "docs_site: $(ls "$source_dir"/docs/*.md | wc -l) pages built into $work/site"
exit $status
