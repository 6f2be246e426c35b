#!/usr/bin/env bash
# The README's two commands on a fresh clone, timed: `make run` (install included, then the
# default scene end to end) and then `make test` in the same clone (its install already done;
# with --no-run the virtualenv's install is timed inside make test),
# each with its wall time and, for make run, the solver's own wall and CPU seconds from the
# workflow's benchmark files, and whether make run reproduced the committed case check and
# correction table of the scene (bench/figures/<scene>_*). The README's fresh-clone and
# make-test figures come from this script's output (bench/figures/fresh_clone.txt: it prints
# to stdout; tee it there).
#
#   bench/fresh_clone.sh [COMMIT] [--no-run | --no-test] [--keep DIR]
#
# COMMIT defaults to HEAD (what is committed: uncommitted edits are not in a clone). Debian
# packages already on the machine are not reinstalled (`make` installs only what is missing),
# so on a machine that has them the install is the virtualenv's alone: the script says which.
# Run it with nothing else on the machine if its figures are to be quoted. --keep DIR keeps
# make run's results as DIR/<scene> (bench/clusters_summary.py DIR/<scene> reads them).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
commit=HEAD
do_run=1
do_test=1
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --no-run) do_run=0 ;;
    --no-test) do_test=0 ;;
    --keep)
      [ $# -ge 2 ] || { echo "--keep needs a directory" >&2; exit 2; }
      keep="$(mkdir -p "$2" && cd "$2" && pwd)"
      shift ;;
    -*) echo "unknown option $1 (--no-run, --no-test, --keep DIR)" >&2; exit 2 ;;
    *) commit="$1" ;;
  esac
  shift
done
work="$(mktemp -d /tmp/coarsedrag-fresh.XXXXXX)"
trap 'rm -rf "$work"' EXIT
git clone -q "$repo" "$work/clone"
git -C "$work/clone" checkout -q "$(git -C "$repo" rev-parse "$commit")"
cd "$work/clone"
echo "fresh clone of $(git rev-parse --short HEAD) in $work/clone on $(nproc) cores, $(date -u +%FT%TZ)"
missing=""
for p in openfoam liggghts openmpi-bin libgl1 libegl1 libxrender1; do
  dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
done
python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || missing="$missing python3-venv"
unset SCENE CORES # make run's defaults, not the caller's environment
echo "Debian packages missing before the run:${missing:- none (so the install is the virtualenv alone)}"

elapsed() { # seconds since $1 as "S s (M min S s)"
  local s=$(($(date +%s) - $1))
  printf '%d s (%d min %d s)' "$s" $((s / 60)) $((s % 60))
}

if [ "$do_run" = 1 ]; then
  t0=$(date +%s)
  make install >"$work/install.log" 2>&1 || { tail -40 "$work/install.log"; echo "make install FAILED"; exit 1; }
  echo "install: $(elapsed "$t0")"
  t1=$(date +%s)
  make run >"$work/run.log" 2>&1 || { tail -40 "$work/run.log"; echo "make run FAILED"; exit 1; }
  echo "make run's workflow: $(elapsed "$t1"); make run in all: $(elapsed "$t0")"
  scene=$(sed -n 's/^SCENE ?= //p' Makefile)
  for f in results/"$scene"/benchmarks/simulate/*.tsv; do
    [ -e "$f" ] || continue
    awk -F'\t' -v f="$(basename "$f")" 'NR == 2 { printf "solver %s: %.0f s wall, %.0f CPU-s\n", f, $1, $NF }' "$f"
  done
  for f in "results/$scene/checks/"*.json; do
    ref="$repo/bench/figures/${scene}_$(basename "$f")"
    [ -e "$ref" ] || continue
    if cmp -s "$f" "$ref"; then same="identical to"; else same="differs from"; fi
    echo "case check $(basename "$f"): $same the committed one"
  done
  if [ -e "$repo/bench/figures/${scene}_corrections.csv" ]; then
    .venv/bin/python - "results/$scene/analysis/corrections.csv" \
      "$repo/bench/figures/${scene}_corrections.csv" <<'PY'
import sys
import pandas as pd
a, b = (pd.read_csv(p) for p in sys.argv[1:])
if a.shape != b.shape:
    print(f"corrections table: {a.shape} rows x columns against the committed {b.shape}")
else:
    num = [c for c in a.columns if a[c].dtype.kind == "f"]
    print(f"corrections table: largest difference from the committed one {(a[num] - b[num]).abs().max().max():.2g}")
PY
  fi
  if [ -n "$keep" ]; then
    rm -rf "${keep:?}/$scene" && cp -a "results/$scene" "$keep/$scene" && echo "results kept in $keep/$scene"
  fi
  safety=$(.venv/bin/python -c "from coarsedrag import config; print(config.validate(config.load('$scene'))['cost']['safety'])")
  .venv/bin/coarsedrag cost "$scene" | awk -F'\t' -v scene="$scene" -v safety="$safety" 'NR > 1 {
    printf "coarsedrag cost %s, %s: %.0f s wall with its %g safety factor, %.0f s without\n",
      scene, $1, $9 * 3600, safety, $9 * 3600 / safety }'
fi
if [ "$do_test" = 1 ]; then
  t2=$(date +%s)
  make test >"$work/test.log" 2>&1 || { tail -40 "$work/test.log"; echo "make test FAILED"; exit 1; }
  echo "make test: $(elapsed "$t2") ($(grep -Eo '[0-9]+ passed[^=]*' "$work/test.log" | tail -1))"
fi
