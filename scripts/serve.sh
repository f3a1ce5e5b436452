#!/usr/bin/env bash
# Serves www/ on http://127.0.0.1:8000 (PORT overrides the port).
set -euo pipefail
cd "$(dirname "$0")/.."
port="${PORT:-8000}"
if [ ! -f www/pkg/avi_playground_bg.wasm ]; then
  echo "[serve] www/pkg/ is missing: run scripts/build-web.sh first" >&2
  exit 1
fi
echo "[serve] open http://127.0.0.1:$port/ (Ctrl-C stops)" >&2
exec python3 -m http.server --bind 127.0.0.1 "$port" -d www
