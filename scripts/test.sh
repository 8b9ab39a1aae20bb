#!/usr/bin/env bash
# One command: install what is missing, build the release preset, run the whole test suite.
# GUI tests run under xvfb-run (ctest wraps them). Exits non-zero on any failure.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
"$root/scripts/install-deps.sh"
export OPENBLAS_NUM_THREADS=1
export QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-}"
start=$(date +%s)
"$root/scripts/build.sh" release
echo "test.sh: build finished in $(( $(date +%s) - start )) s"
ctest --preset release -j "$(nproc)" "$@"
echo "test.sh: build and tests finished in $(( $(date +%s) - start )) s"
