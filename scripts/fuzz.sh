#!/usr/bin/env bash
# Fuzzes the parsers that read user files: the scene parser (with validation and the plan) and
# the VTU reader behind `wgsph inspect`. Each target runs for SECONDS (default 600) and the
# script ends with one line per target: runs made and whether any input crashed it.
# Needs a nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`).
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/../fuzz"

seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene_parser vtu_reader)

# Seeds: the bundled scenes for the parser; a VTU the exporter wrote, when one is at hand.
mkdir -p corpus/scene_parser corpus/vtu_reader
cp ../scenes/*.toml corpus/scene_parser/ 2>/dev/null || true
find ../target -name '*.vtu' -size -200k 2>/dev/null | head -n 4 | while read -r f; do
  cp "$f" "corpus/vtu_reader/$(basename "$(dirname "$f")")-$(basename "$f")"
done

summary=()
for target in "${targets[@]}"; do
  log="$(mktemp)"
  echo "fuzz.sh: $target for ${seconds}s" >&2
  status=0
  cargo +nightly fuzz run "$target" "corpus/$target" -- \
    -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=4096 -print_final_stats=1 \
    >"$log" 2>&1 || status=$?
  runs="$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' | tail -n 1)"
  if [ "$status" -eq 0 ]; then
    verdict="no crash"
  else
    verdict="FAILED (exit $status); see fuzz/artifacts/$target and $log"
    tail -n 30 "$log" >&2
  fi
  summary+=("$target: ${runs:-?} runs in ${seconds}s, $verdict")
done

echo
printf '%s\n' "${summary[@]}"
for line in "${summary[@]}"; do
  case "$line" in *FAILED*) exit 1 ;; esac
done
