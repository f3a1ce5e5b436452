#!/usr/bin/env bash
# The test command (README): formatting, clippy for native and wasm32, the
# native tests, the wasm build of the page, wasm-bindgen tests in headless
# Chromium, and the page's end-to-end tests. Installs what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --check
step "clippy (native)"
cargo clippy --all-targets -- -D warnings
step "clippy (wasm32)"
cargo clippy --all-targets --target wasm32-unknown-unknown -- -D warnings
step "core builds for wasm32"
cargo build --lib --target wasm32-unknown-unknown
step "native tests"
cargo test
step "runner: paper simulation 1 headless"
cargo run --release --quiet --bin avi -- run maps/paper-sim1.json
step "page build (with the test hooks)"
bash scripts/build-web.sh --test-hooks
step "wasm-bindgen tests in headless Chromium"
wasm-pack test --headless --chrome -- --test wasm
step "page tests in headless Chromium"
node --test tests/web/
