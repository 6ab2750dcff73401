#!/usr/bin/env bash
# Copies what an experiment run finished into a folder meant for the repository (docs/results/…):
# the tables (Markdown + CSV), each finished cell's results.csv, summary.json and timing.json (not steps.csv),
# Table 1's per-suite rows, and the case figures and tables. Resuming from the copy:
#   mkdir -p out/paper && cp -r docs/results/paper/cells out/paper/   (finished cells are reused)
#   packages/uap_experiments/scripts/export_experiment_results.sh OUT DEST
set -euo pipefail
src="${1:?usage: export_experiment_results.sh OUT_DIR DEST_DIR}"
dst="${2:?usage: export_experiment_results.sh OUT_DIR DEST_DIR}"
[ -d "$src" ] || { echo "export_experiment_results.sh: $src: no such folder" >&2; exit 2; }
mkdir -p "$dst"
copied=0
while IFS= read -r -d '' f; do
  rel="${f#"$src"/}"
  mkdir -p "$dst/$(dirname "$rel")"
  cp "$f" "$dst/$rel"
  copied=$((copied + 1))
done < <(find "$src" \( -path "$src/tables/*" -o -path "$src/prediction/*.json" \
            -o -path "$src/cells/*/results.csv" -o -path "$src/cells/*/summary.json" -o -path "$src/cells/*/timing.json" \
            -o -path "$src/cases/*" \) -type f -not -path "*.partial/*" -print0)
echo "copied $copied files from $src to $dst"
