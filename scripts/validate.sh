#!/usr/bin/env bash
# The paper's validation (§VI-A) on this machine, as docs/validation.md reports it: the closed loop on
# the built-in scenario `paper` with equal parameters, the sensitivity sweeps of the controller's
# E (±20 %), μ_n and d_n, three runs of the threaded loop (Fig. 6) and the speed benchmark (three runs). Needs a release build
# (scripts/build.sh release). Writes OUT/validation.txt (the tables as needlesteer-cli prints them)
# and each run's CSV, JSON and PNG under OUT. Takes about two minutes on two cores.
#   scripts/validate.sh [OUT]      (default: build/validation)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="$root/build/release/bin/needlesteer-cli"
out="${1:-$root/build/validation}"
[[ -x "$cli" ]] || { echo "validate.sh: $cli not found: run scripts/build.sh release first" >&2; exit 1; }
mkdir -p "$out"
export OPENBLAS_NUM_THREADS=1
report="$out/validation.txt"
{
  echo "# needlesteer-cli validation, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, commit $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo
  echo "## Equal parameters (insert --scenario paper)"
  "$cli" insert --scenario paper --out "$out/equal" --json
  echo
  for sweep in "tissue.E 1040,1300,1560" "mu_n 0,0.2,0.4,0.6,0.8,0.9,0.95,1.0" "d_n 0.005,0.01,0.02,0.04"; do
    set -- $sweep
    echo "## Sweep of the controller's $1"
    "$cli" sweep --scenario paper --param "$1" --values "$2" --out "$out/sweep-$1"
    echo
  done
  echo "## The threaded loop of Fig. 6 (insert --scenario paper --set loop.mode=threaded, three runs, real time)"
  for run in 1 2 3; do "$cli" insert --scenario paper --set loop.mode=threaded --out "$out/threaded-$run" --json; done
  echo
  echo "## Speed (bench --scenario paper, three runs)"
  for run in 1 2 3; do "$cli" bench --scenario paper --json; done
} | tee "$report"
echo "validate.sh: written $report"
