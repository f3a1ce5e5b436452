#!/usr/bin/env bash
# Remakes every picture of README.md and docs/ (docs/img/), from the
# project's own runs:
#
#   docs/img/page-forces.png    the page test's screenshot of paper-sim1 with
#                               its forces drawn (tests/web/teach.test.mjs)
#   docs/img/claim/             `avi sweep --report` of the paper's claim
#                               re-tested (docs/experiments.md), 1,200 runs
#   docs/img/claim-remedies/    the same with the remedies beyond the paper on
#   docs/img/suite/             the generalisation suite's held-out half, from
#                               its committed rows (results/suite/), per family
#
#   bash scripts/figures.sh [--no-page] [--no-claim]
#
# The claim re-test runs 2 x 1,200 runs (about 3 minutes on 2 cores); the
# page screenshot builds the page and runs one page test file.
set -euo pipefail
cd "$(dirname "$0")/.."
page=1
claim=1
for a in "$@"; do
  case "$a" in
    --no-page) page=0 ;;
    --no-claim) claim=0 ;;
    *) echo "figures.sh: unknown option $a (see the comment at the top of scripts/figures.sh)" >&2; exit 2 ;;
  esac
done
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
cargo build --release --quiet --bin avi
avi="$PWD/target/release/avi"
mkdir -p docs/img

if [ "$claim" = 1 ]; then
  vary=obstacle_shift=0.15,obstacle_size=0.25,heading=0.5,start=0.1,goal=0.1,delay=3
  "$avi" sweep paper-sim1 paper-sim2 paper-multi --variants 200 --vary "$vary" \
    --quiet --report docs/img/claim > /dev/null
  "$avi" sweep paper-sim1 paper-sim2 paper-multi --variants 200 --vary "$vary" \
    --set beyond_paper=on --quiet --report docs/img/claim-remedies > /dev/null
fi

"$avi" suite summarize --manifest results/suite/report-seed16/manifest.json \
  results/suite/report-seed16/rows.jsonl --report docs/img/suite > /dev/null

if [ "$page" = 1 ]; then
  bash scripts/setup.sh > /dev/null
  bash scripts/build-web.sh --test-hooks > /dev/null
  node --test --test-name-pattern 'rays inside the security zone' tests/web/teach.test.mjs > /dev/null
  cp test-artifacts/teach-forces-1280.png docs/img/page-forces.png
fi
echo "figures.sh: docs/img/ remade" >&2
