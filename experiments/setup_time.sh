#!/usr/bin/env bash
# The Makefile's set-up timed with and without pip's bytecode compilation, in turns, from a clone.
#
#     bash benchmarks/setup_time.sh [ROUNDS]     # 2 by default; run it alone on the machine
#
# Each round makes a fresh venv under a temporary folder, installs torch and the package with its
# extras as the Makefile does (with pip's default compilation, then with --no-compile), and times
# the first import of the harness, the report and the zoo, which compiles what they use.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for _ in $(seq "$rounds"); do
  for variant in compile no-compile; do
    flag=()
    [ "$variant" = no-compile ] && flag=(--no-compile)
    rm -rf "$work/venv"
    start=$(date +%s.%N)
    python3 -m venv "$work/venv"
    "$work/venv/bin/python" -m pip install --quiet "${flag[@]}" -c constraints.txt torch==2.13.0 > /dev/null
    "$work/venv/bin/python" -m pip install --quiet "${flag[@]}" -c constraints.txt -e '.[dev,zoo,bench,ray]' > /dev/null
    middle=$(date +%s.%N)
    "$work/venv/bin/python" -c "import benchmarks.harness, benchmarks.report, sb3_contcontrol.zoo"
    end=$(date +%s.%N)
    printf '%s: set-up %.1f s, first import %.1f s\n' "$variant" "$(echo "$middle - $start" | bc)" "$(echo "$end - $middle" | bc)"
  done
done
