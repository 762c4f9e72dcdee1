#!/usr/bin/env bash
# Does what a new user does, where a new user does it: clones the committed HEAD into an
# empty temporary folder (nothing beside the clone) and runs the README's two commands there,
# `make demo`, then `make test`. Passes only if both do and the demo left the results it
# names. With --demo-only it stops after the demo. The folder is removed at the end.
# Uncommitted changes are not part of the check: it tests what a clone gets.
set -euo pipefail
root=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
commit=$(git -C "$root" rev-parse HEAD)
mode=${1:-all}
[[ $mode == all || $mode == --demo-only ]] || { echo "fresh-clone-check: unknown argument '$1' (the only option is --demo-only)" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/vecusim-fresh-clone.XXXXXX")
trap 'rm -rf "$work"' EXIT
git clone -q --no-hardlinks "$root" "$work/vecusim"
git -C "$work/vecusim" checkout -q --detach "$commit"
cd "$work/vecusim"
echo "fresh-clone-check: $commit cloned into $work/vecusim, a folder with nothing else in it"

start=$SECONDS
make demo
demo_seconds=$((SECONDS - start))
for f in results/recuperation_mil/report.html results/recuperation_sil/report.html \
         results/compare/compare.html results/recuperation_sil/summary.json; do
  [[ -s $f ]] || { echo "fresh-clone-check: make demo did not write $f" >&2; exit 1; }
done
grep -q '"status": "ok"' results/recuperation_sil/summary.json ||
  { echo "fresh-clone-check: the SiL run's summary.json does not say ok" >&2; exit 1; }
echo "fresh-clone-check: make demo passed in ${demo_seconds} s"
[[ $mode == --demo-only ]] && exit 0

start=$SECONDS
make test
echo "fresh-clone-check: make test passed in $((SECONDS - start)) s"
