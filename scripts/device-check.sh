#!/usr/bin/env bash
# What waits for a real GPU, as one run of a few minutes on a leased machine that has no Rust
# toolchain: a release binary built here travels with the tree.
#
#   scripts/device-check.sh [--quick] [--reference DIR] [--only-validate] WGSPH OUT
#
# In order, each step's output in OUT/work/<step>, and OUT/summary.md gathering the tables:
#   1. the adapter (`wgsph info`);
#   2. the Martin & Moyce validation with Tait and with DFSPH, and with --reference DIR (the OUT
#      of an earlier run of this script, e.g. with --only-validate on lavapipe) each front error
#      beside the reference's: different hardware rounds differently, so the two must agree to
#      a point, not to the bit;
#   3. throughput and per-pass costs of the dam break scaled to 80k, 400k and 1M particles
#      (`wgsph bench --sizes`, its CSV and plot copied to OUT);
#   4. the stability runs: the paper's 80k dam break and its 400k version, their whole 3 s,
#      no outputs (the summary's watchdog, retries and wall time);
#   5. where a run's GPU time goes (`wgsph bench --profile`): the DFSPH dam break and the 80k
#      dam break's first second;
#   6. density's two walks over the cells at 80k (`wgsph bench --other-walk`): a GPU takes the
#      per-particle walk, and this says what the shared one would do there.
# OUT ends with summary.md, sizes.csv, sizes.png and work.tar.gz (everything else), which fits
# what the device tool brings back. --quick runs every step at a size lavapipe finishes in a
# few minutes, to check this script itself. A step that fails is reported and the rest run;
# the exit status is then non-zero.
set -uo pipefail

quick=0
only_validate=0
reference=""
while [[ $# -gt 0 ]]; do
    case "$1" in
    --quick) quick=1; shift ;;
    --only-validate) only_validate=1; shift ;;
    --reference) reference="$2"; shift 2 ;;
    -h | --help) sed -n '2,/^set /p' "$0" | sed '$d'; exit 0 ;;
    *) break ;;
    esac
done
if [[ $# -ne 2 ]]; then
    echo "usage: $0 [--quick] [--reference DIR] [--only-validate] WGSPH OUT" >&2
    exit 2
fi
wgsph="$(realpath "$1")"
out="$2"
if [[ ! -x "$wgsph" ]]; then
    echo "error: $1 is not an executable wgsph binary (build one with cargo build --release)" >&2
    exit 2
fi
if [[ -n "$reference" ]]; then
    # An earlier run's validation tables, from its work.tar.gz.
    unpacked="$(mktemp -d)"
    if ! tar -xzf "$reference/work.tar.gz" -C "$unpacked" work/validate 2>/dev/null; then
        echo "error: --reference $reference holds no work.tar.gz with work/validate from an earlier run of $0" >&2
        exit 2
    fi
    reference="$unpacked"
fi
work="$out/work"
mkdir -p "$work"
summary="$out/summary.md"
: >"$summary"
failed=()
started=$SECONDS
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"

note() { printf '%s\n' "$*" | tee -a "$summary"; }
# Runs one step, its output in work/<name>.log; a failure is noted and the script goes on.
step() {
    local name="$1"
    shift
    local begun=$SECONDS
    echo "device-check: $name ($(date -u +%H:%M:%S), $((SECONDS - started)) s in)" >&2
    if "$@" >"$work/$name.log" 2>&1; then
        echo "device-check: $name done in $((SECONDS - begun)) s" >&2
    else
        echo "device-check: $name FAILED after $((SECONDS - begun)) s; the end of its log:" >&2
        tail -20 "$work/$name.log" >&2
        failed+=("$name")
    fi
}
# The line `wgsph validate` prints for an error ("RMS relative error over 15 points: 8.51%").
front_error() { sed -n 's/^RMS relative error over [0-9]* points: \([0-9.]*\)%$/\1/p' "$1" 2>/dev/null; }
fitted_error() { sed -n 's/^With the measurements.* clock origin fitted (offset T = [0-9.]*): \([0-9.]*\)%$/\1/p' "$1" 2>/dev/null; }

note "# device check"
note ""
note "$(date -u '+%Y-%m-%d %H:%M UTC'), $(uname -m), quick: $quick"
note ""

# 1. The adapter.
step info "$wgsph" info
note '```'
head -12 "$work/info.log" | tee -a "$summary" >/dev/null
note '```'
note ""
# A GPU run that fell back to a software adapter (a missing Vulkan loader or driver) would
# measure the wrong machine.
if [[ $quick -eq 0 && $only_validate -eq 0 ]] && grep -qE '^type +Cpu' "$work/info.log"; then
    note "**The adapter is a CPU one: install or carry the Vulkan loader and driver first.**"
    note ""
    failed+=("info: a CPU adapter")
fi

# 2. Validation, beside the reference.
mkdir -p "$work/validate"
step validate_tait "$wgsph" validate scenes/martin_moyce.toml --out "$work/validate/tait"
step validate_dfsph "$wgsph" validate scenes/martin_moyce_dfsph.toml --out "$work/validate/dfsph"
note "## Martin & Moyce: front RMS error (clock origin fitted)"
note ""
note "| scene | this adapter | reference | difference |"
note "|---|---:|---:|---:|"
for solver in tait dfsph; do
    table="$work/validate/$solver/martin_moyce.md"
    here="$(front_error "$table")"
    here_fitted="$(fitted_error "$table")"
    there="-"
    there_fitted="-"
    difference="-"
    if [[ -n "$reference" ]]; then
        there="$(front_error "$reference/work/validate/$solver/martin_moyce.md")"
        there_fitted="$(fitted_error "$reference/work/validate/$solver/martin_moyce.md")"
        if [[ -n "$here" && -n "$there" ]]; then
            difference="$(awk -v a="$here" -v b="$there" 'BEGIN { printf "%+.2f pp", a - b }')"
            if ! awk -v a="$here" -v b="$there" 'BEGIN { exit !(a - b < 1 && b - a < 1) }'; then
                difference="$difference (more than a point)"
                failed+=("validate_$solver against the reference")
            fi
        fi
    fi
    note "| $solver | ${here:-failed}% (${here_fitted:-?}%) | $there% ($there_fitted%) | $difference |"
done
note ""

if [[ $only_validate -eq 0 ]]; then
    # --quick: the 80k run's first frame of steps, the 400k run's set-up and first frame only.
    declare -A frames
    if [[ $quick -eq 1 ]]; then
        sizes="2000,4000"
        size_steps=5
        frames=([dam_break_80k]="--frames 2" [dam_break_400k]="--frames 1")
        profile_frames=2
    else
        sizes="80000,400000,1000000"
        size_steps=50
        frames=([dam_break_80k]="" [dam_break_400k]="")
        profile_frames=31
    fi

    # 3. Throughput at scale.
    step sizes "$wgsph" bench --sizes "$sizes" --steps "$size_steps" --warmup 5 --out "$work/sizes"
    note "## Throughput (\`wgsph bench --sizes $sizes --steps $size_steps\`)"
    note ""
    cat "$work/sizes/sizes.md" >>"$summary" 2>/dev/null || note "(no table: the step failed)"
    note ""
    cp "$work/sizes/sizes.csv" "$work/sizes/sizes.png" "$out/" 2>/dev/null

    # 4. Stability at 80k and 400k, the whole 3 s.
    note "## Stability runs (\`wgsph run SCENE --outputs none\`)"
    note ""
    for scene in dam_break_80k dam_break_400k; do
        # shellcheck disable=SC2086 # the frame option is one word or none
        step "run_$scene" "$wgsph" run "scenes/$scene.toml" --outputs none --out "$work/$scene" ${frames[$scene]}
        note "### $scene"
        note '```'
        grep -E '^(adapter|particles|frames|steps|simulated time|wall time|particle-steps/s|watchdog|wall impulses|guard events|error)' \
            "$work/run_$scene.log" >>"$summary" || note "(no summary: the run failed; see work/run_$scene.log)"
        note '```'
        note ""
    done

    # 5. Where a run's GPU time goes.
    step profile "$wgsph" bench --profile scenes/martin_moyce_dfsph.toml
    step profile_80k "$wgsph" bench --profile --frames "$profile_frames" scenes/dam_break_80k.toml
    note "## A run's GPU time, pass by pass (\`wgsph bench --profile\`)"
    note ""
    for name in profile profile_80k; do
        grep -v '^bench: ' "$work/$name.log" >>"$summary" || true
    done

    # 6. Density's walks on this adapter.
    step walks "$wgsph" bench scenes/dam_break_80k.toml --steps "$size_steps" --warmup 5 --other-walk
    note "## Density's walks over the cells (\`wgsph bench --other-walk\`)"
    note ""
    grep -v '^bench: ' "$work/walks.log" >>"$summary" || true
fi

note ""
note "$((SECONDS - started)) s in all; failed steps: ${failed[*]:-none}"
tar -czf "$out/work.tar.gz" -C "$out" work && rm -rf "$work"
[[ ${#failed[@]} -eq 0 ]]
