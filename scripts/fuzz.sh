#!/usr/bin/env bash
# Coverage-guided fuzzing of every decoder and the editor (fuzz/, cargo-fuzz,
# libFuzzer). Nightly Rust is used here only; the test command stays on stable
# and replays the committed corpus (tests/fuzz_corpus.rs).
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]   run each target SECONDS (default 60)
#   bash scripts/fuzz.sh --minimize [TARGET...]  rebuild fuzz/corpus/ from the seeds
#                                                and the work corpus (cargo fuzz cmin)
#
# A run starts from the committed corpus (fuzz/corpus/<target>/, read only) and
# keeps what it finds in fuzz/target/corpus/<target>/ (not committed); crashes go
# to fuzz/artifacts/<target>/. Limits: -timeout=1 (s) and -rss_limit_mb=512.
# FUZZ_JOBS=2 runs two targets at a time (default 1). Each target's libFuzzer
# log is fuzz/target/logs/<target>.log; a summary line per target is printed.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

TARGETS_ALL=(scenario_json share_link movingai_map movingai_scen ros_yaml pgm ros_pair editor lesson)

# What the script needs: nightly and cargo-fuzz.
if ! rustup run nightly rustc --version >/dev/null 2>&1; then
  rustup toolchain install nightly --profile minimal
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  cargo +nightly install cargo-fuzz --locked
fi

# The sanitizer is off: the crate has no unsafe code, and without ASan the
# targets run about twice as fast (overflow checks stay on: debug assertions).
# The editor target spends its time stepping worlds, not comparing input bytes
# with constants, so it is built without trace-compares (it runs faster),
# in a target folder of its own. The fuzz crate always builds under fuzz/target.
fuzz() { # fuzz SUBCOMMAND TARGET ARGS...
  local sub=$1 t=$2
  shift 2
  local extra=()
  [[ $t != editor ]] || extra=(--no-trace-compares --target-dir fuzz/target/no-trace-compares)
  env -u CARGO_TARGET_DIR cargo +nightly fuzz "$sub" -s none "${extra[@]}" "$t" "$@"
}
build_all() {
  env -u CARGO_TARGET_DIR cargo +nightly fuzz build -s none
  fuzz build editor
}

if [[ "${1:-}" == "--minimize" ]]; then
  shift
  targets=("$@")
  [[ ${#targets[@]} -gt 0 ]] || targets=("${TARGETS_ALL[@]}")
  seeds=fuzz/target/seeds
  rm -rf "$seeds"
  AVI_SEED_DIR="$PWD/$seeds" cargo test --quiet --test fuzz_corpus -- --ignored write_seed_corpus
  build_all
  for t in "${targets[@]}"; do
    mkdir -p "fuzz/corpus/$t"
    cp -r "$seeds/$t/." "fuzz/corpus/$t/" 2>/dev/null || true
    # What the runs found, up to 4 KB an input (the committed corpus stays small).
    find "fuzz/target/corpus/$t" -type f -size -4k -exec cp {} "fuzz/corpus/$t/" \; 2>/dev/null || true
    # cmin keeps a small set of inputs that covers every edge all of them cover
    # (greedy set cover, hit counts ignored: a few hundred KB in all).
    fuzz cmin "$t" "fuzz/corpus/$t" -- -timeout=1 -rss_limit_mb=512 -use_counters=0 -set_cover_merge=1 \
      >"fuzz/target/cmin-$t.log" 2>&1
    echo "$t: $(find "fuzz/corpus/$t" -type f | wc -l) files," \
      "$(($(find "fuzz/corpus/$t" -type f -exec cat {} + | wc -c) / 1024)) KB"
  done
  exit 0
fi

seconds="${1:-60}"
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=("${TARGETS_ALL[@]}")
jobs="${FUZZ_JOBS:-1}"

build_all
mkdir -p fuzz/target/logs

# Runs one target; prints its executions, time, rate, coverage and result.
run_one() {
  local t=$1 log=fuzz/target/logs/$1.log
  mkdir -p "fuzz/target/corpus/$t" "fuzz/corpus/$t"
  local start=$SECONDS rc=0
  fuzz run "$t" "fuzz/target/corpus/$t" "fuzz/corpus/$t" -- \
    -max_total_time="$seconds" -timeout=1 -rss_limit_mb=512 -print_final_stats=1 >"$log" 2>&1 || rc=$?
  local execs rate cov
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
  local result="no crash, no timeout, no OOM"
  [[ $rc -eq 0 ]] || result="FAILED (exit $rc): see $log and fuzz/artifacts/$t/"
  echo "$t: ${execs} executions in $((execs / (rate > 0 ? rate : 1))) s of fuzzing (${rate}/s;" \
    "$((SECONDS - start)) s with the build), coverage ${cov}, ${result}"
  return $rc
}

failed=0
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [[ $running -ge $jobs ]]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while [[ $running -gt 0 ]]; do
  wait -n || failed=1
  running=$((running - 1))
done
exit $failed
