#!/usr/bin/env bash
# The whole thing on a fresh machine: tools, build, and the page on
# http://127.0.0.1:8000 with the paper's simulation 1 open and running.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh && scripts/build-web.sh && scripts/serve.sh
