#!/usr/bin/env bash
# The paper's validation (§VI-A) on this machine, as docs/validation.md reports it: the closed loop on
# the built-in scenario `paper` with equal parameters, the sensitivity sweeps of the controller's
# E (±20 %, ±30 %), μ_n and d_n, noisy and late markers, both axial laws (issue 17: paper and coulomb),
# three runs of the threaded loop (Fig. 6) and the speed benchmarks (three runs). Needs a release build
# (scripts/build.sh release). Writes OUT/validation.txt (the tables as needlesteer-cli prints them)
# and each run's CSV, JSON and PNG under OUT. Takes about four minutes on two cores.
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
  for sweep in "tissue.E 910,1040,1300,1560,1690" "mu_n 0,0.2,0.4,0.6,0.8,0.9,0.95,1.0" "d_n 0.005,0.01,0.02,0.04"; do
    set -- $sweep
    echo "## Sweep of the controller's $1"
    "$cli" sweep --scenario paper --param "$1" --values "$2" --out "$out/sweep-$1"
    echo
  done
  echo "## Markers with 0.1 mm of noise, 2 commands late (plant side)"
  "$cli" insert --scenario paper --plant markers.noise=1e-4 --plant markers.latency=2 --out "$out/noise-latency" --json
  echo
  echo "## The rate-independent shaft friction (axial_law coulomb, docs/mechanics.md): equal, E ±20/30 %, noise, mu_n"
  "$cli" insert --scenario paper --set axial_law=coulomb --out "$out/coulomb-equal" --json
  for e in 910 1040 1560 1690; do
    "$cli" insert --scenario paper --set axial_law=coulomb --controller tissue.E=$e --out "$out/coulomb-E$e" --json
  done
  "$cli" insert --scenario paper --set axial_law=coulomb --plant markers.noise=1e-4 --plant markers.latency=2 \
    --out "$out/coulomb-noise-latency" --json
  for mu in 0 0.05 0.2 0.3 0.5 0.7 0.9; do
    "$cli" insert --scenario paper --set axial_law=coulomb --controller mu_n=$mu --out "$out/coulomb-mu$mu" --json
  done
  echo
  echo "## Converged steps (bench --newton 30: the forward step one-step and with Newton, iterations per step)"
  "$cli" bench --mode both --steps 100 --newton 30 --json
  echo
  echo "## The threaded loop of Fig. 6 (insert --scenario paper --set loop.mode=threaded, three runs, real time)"
  for run in 1 2 3; do "$cli" insert --scenario paper --set loop.mode=threaded --out "$out/threaded-$run" --json; done
  echo
  echo "## Speed (bench --scenario paper, three runs)"
  for run in 1 2 3; do "$cli" bench --scenario paper --json; done
} | tee "$report"
echo "validate.sh: written $report"
