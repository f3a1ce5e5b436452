#!/usr/bin/env bash
# The generalisation suite (docs/suite.md): generates a
# half of it, runs its scenes through `avi sweep` (both controllers unless
# told otherwise) and writes the table per family and controller. Outside
# CI: a whole half takes hours on a 2-core machine; CI runs the slice of
# tests/suite.rs instead.
#
#   bash scripts/suite.sh [--half choose|report|all] [--seed S] [--out DIR]
#                         [--sample N] [--count N] [--max-robots N] [--max-plan M]
#                         [--threads N] [-- MORE SWEEP OPTIONS...]
#
#   --half     the half to run (default: choose; report is run once, at the end)
#   --sample N runs N of the half's scenes, evenly spread over it in name
#              order (so over the families in proportion), to time a run
#   --count, --max-robots, --max-plan   passed to `avi suite generate`
#   --threads  passed to `avi sweep`; after `--`, any other sweep option
#              (e.g. --controllers adaptive, --set beyond_paper=off)
#
# Writes to DIR (default target/suite/HALF-seedS):
#   manifest.json, scenes/   the generated scenes (avi suite generate)
#   draws.txt                the draws refused, per family
#   rows.jsonl               the sweep's rows, one per run
#   sweep-summary.txt        the sweep's own summary, per scene
#   families.txt, .json      per family and controller: arrived, collisions, clearance, ...
#   time.txt                 runs, wall and CPU seconds, seconds per run
set -euo pipefail
cd "$(dirname "$0")/.."
half=choose
seed=1
out=""
sample=""
gen=()
sweep=()
while [ $# -gt 0 ]; do
  case "$1" in
    --half | --seed | --out | --sample | --count | --max-robots | --max-plan | --threads)
      [ $# -ge 2 ] || { echo "suite.sh: $1 needs a value" >&2; exit 2; }
      case "$1" in
        --half) half="$2" ;;
        --seed) seed="$2" ;;
        --out) out="$2" ;;
        --sample) sample="$2" ;;
        --threads) sweep+=("$1" "$2") ;;
        *) gen+=("$1" "$2") ;;
      esac
      shift 2
      ;;
    --) shift; sweep+=("$@"); break ;;
    *) echo "suite.sh: unknown option $1 (see the comment at the top of scripts/suite.sh)" >&2; exit 2 ;;
  esac
done
out="${out:-target/suite/$half-seed$seed}"
if [ -e "$out/scenes" ]; then
  echo "suite.sh: $out/scenes exists already; remove $out or give another --out" >&2
  exit 2
fi
export PATH="$HOME/.cargo/bin:$PATH"
cargo build --release --quiet --bin avi
avi="$PWD/target/release/avi"
mkdir -p "$out"
"$avi" suite generate --out "$out" --half "$half" --seed "$seed" ${gen[@]+"${gen[@]}"} | tee "$out/draws.txt"
mapfile -t scenes < <(ls "$out"/scenes/*.json | sort)
if [ -n "$sample" ]; then
  n=${#scenes[@]}
  [ "$sample" -ge 1 ] 2>/dev/null || { echo "suite.sh: --sample $sample must be a whole number of at least 1" >&2; exit 2; }
  picked=()
  for ((i = 0; i < sample && i < n; i++)); do
    picked+=("${scenes[$((i * n / sample))]}")
  done
  scenes=("${picked[@]}")
fi
echo "suite.sh: running ${#scenes[@]} scenes of $out/scenes" >&2
TIMEFORMAT="%R %U"
{ time "$avi" sweep "${scenes[@]}" --jsonl "$out/rows.jsonl" ${sweep[@]+"${sweep[@]}"} > "$out/sweep-summary.txt"; } 2> "$out/time.raw"
grep -v '^[0-9.]* [0-9.]*$' "$out/time.raw" >&2 || true
read -r wall cpu < <(tail -n 1 "$out/time.raw")
rm -f "$out/time.raw"
runs=$(wc -l < "$out/rows.jsonl")
awk -v s="${#scenes[@]}" -v r="$runs" -v w="$wall" -v c="$cpu" 'BEGIN {
  printf "scenes %d, runs %d, wall %.1f s, cpu %.1f s: %.2f s wall and %.2f s cpu a run\n", s, r, w, c, w / r, c / r }' | tee "$out/time.txt"
"$avi" suite summarize --manifest "$out/manifest.json" "$out/rows.jsonl" --json "$out/families.json" | tee "$out/families.txt"
