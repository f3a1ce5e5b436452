#!/usr/bin/env bash
# Builds the page: compiles the crate to wasm and writes www/pkg/ (no serving).
# Usage: scripts/build-web.sh [--dev] [--test-hooks]
#   --dev         unoptimised build
#   --test-hooks  adds the exports only the page tests use (cargo feature test-hooks)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
if ! command -v wasm-pack >/dev/null 2>&1 || ! command -v wasm-bindgen >/dev/null 2>&1 \
  || [ ! -x node_modules/.bin/wasm-opt ] \
  || ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  scripts/setup.sh
fi
profile=--release
cargo_args=()
for arg in "$@"; do
  case "$arg" in
    --dev) profile=--dev ;;
    --test-hooks) cargo_args=(-- --features test-hooks) ;;
    *) echo "[build-web] unknown option $arg (expected --dev or --test-hooks)" >&2; exit 2 ;;
  esac
done
# A target dir of its own keeps the wasm build from waiting on native builds' locks.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target/web}"
# 128-bit SIMD (every current browser has it: Chrome 91, Firefox 89, Safari 16.4)
# makes the step about 25% faster; AVI_WASM_SIMD=0 builds without it.
if [ "${AVI_WASM_SIMD:-1}" != 0 ]; then
  export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:-} -C target-feature=+simd128"
fi
wasm-pack build --target web "$profile" --out-dir www/pkg --no-typescript --no-pack ${cargo_args[@]+"${cargo_args[@]}"}
rm -f www/pkg/.gitignore
echo "[build-web] page ready in www/ (serve it with scripts/serve.sh)" >&2
