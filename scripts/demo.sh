#!/usr/bin/env bash
# One command: install what is missing, build the release preset, start the GUI on the demo case (the
# phantom generated, imported, segmented, meshed and planned along its thread: the planning step).
# Without a display it runs the headless demo through needlesteer-cli instead, and says so.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" release
bin="$root/build/release/bin"
if [[ -n "${DISPLAY:-}" || -n "${WAYLAND_DISPLAY:-}" ]]; then
  exec "$bin/needlesteer" --demo "$@"
fi
echo "demo.sh: no display found (DISPLAY and WAYLAND_DISPLAY are unset): running the headless demo."
exec "$bin/needlesteer-cli" demo "$@"
