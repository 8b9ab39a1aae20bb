#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release). Used by test.sh and demo.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-release}"
cd "$root"
cmake --preset "$preset" >/dev/null
jobs="${NEEDLESTEER_JOBS:-$(nproc)}"
cmake --build --preset "$preset" -j "$jobs"
