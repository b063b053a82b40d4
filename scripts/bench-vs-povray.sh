#!/usr/bin/env bash
# bench-vs-povray.sh: whole-process time of POV-Ray 3.7 on ../shared/reference/cornell.pov
# against `cardray render examples/scenes/cornell.toml` (512x512, the scene's own sampling:
# 4x4 jittered camera rays, a 4x4 jittered area light), both on the same number of threads,
# in one run on one machine. POV-Ray renders with the command line of cornell.pov's header,
# its thread count (+WT) replaced by THREADS.
#
# Usage: scripts/bench-vs-povray.sh       (from anywhere inside the repository)
# Environment:
#   SHARED=DIR            where reference/cornell.pov lives      (default: <repo>/../shared)
#   OUT=DIR               the markdown report                     (default: <repo>/bench-results)
#   CARGO_TARGET_DIR=DIR  cargo's target directory                (default: <repo>/target)
#   THREADS=N             threads for both renderers              (default 2)
#   RUNS=N WARMUP=N       runs per command (default 3) and hyperfine warm-up runs (default 0)
#   NO_BUILD=1            use the release binary as it is (no cargo build)
#   NO_HYPERFINE=1        use the bash loop even if hyperfine is installed
#   NATIVE=1              also build with RUSTFLAGS="-C target-cpu=native" (into
#                         NATIVE_TARGET_DIR, default <repo>/target-native) and time that too
#                         (Debian's POV-Ray is a generic x86-64 build; default: not)
#   BASELINE=BIN          also time this cardray binary (say, a copy of the release binary
#                         before a change: before and after side by side in one run)
#   PORTABLE=1            also time the release binary with CARDRAY_SIMD=portable (wide's
#                         SSE2 lanes, the fallback when the CPU has no AVX2; by default the
#                         binary runs the fastest lanes its CPU has, found at run time)
# POV-Ray is Debian's `povray` package (apt-get install povray). Exits non-zero when a build
# or a render fails; skips (exit 0, with a message) when ../shared or povray is missing.
set -euo pipefail

die() {
    echo "bench-vs-povray: error: $*" >&2
    exit 1
}

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SHARED=${SHARED:-$ROOT/../shared}
OUT=${OUT:-$ROOT/bench-results}
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
THREADS=${THREADS:-2}
RUNS=${RUNS:-3}
WARMUP=${WARMUP:-0}
POV=$SHARED/reference/cornell.pov
SCENE=$ROOT/examples/scenes/cornell.toml
CARDRAY=$TARGET/release/cardray
NATIVE=${NATIVE:-0}
NATIVE_TARGET=${NATIVE_TARGET_DIR:-$ROOT/target-native}
NATIVE_CARDRAY=$NATIVE_TARGET/release/cardray
BASELINE=${BASELINE:-}
REPORT=$OUT/bench-vs-povray.md

if [[ ! -f $POV ]]; then
    echo "bench-vs-povray: skipped: $POV not found (set SHARED=... to the directory holding reference/cornell.pov)" >&2
    exit 0
fi
if ! command -v povray >/dev/null; then
    echo "bench-vs-povray: skipped: 'povray' is not on PATH (Debian: apt-get install povray)" >&2
    exit 0
fi
[[ $THREADS =~ ^[1-9][0-9]*$ ]] || die "THREADS must be a positive number"
mkdir -p "$OUT"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/bench-vs-povray.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

# ---- build ------------------------------------------------------------------------------
if [[ -z ${NO_BUILD:-} ]]; then
    command -v cargo >/dev/null || die "'cargo' is not on PATH"
    echo "building Rust: cargo build --release -p cardray-host (target dir $TARGET)" >&2
    (cd "$ROOT" && CARGO_TARGET_DIR=$TARGET cargo build --release -p cardray-host) \
        || die "cargo build --release -p cardray-host failed"
    if [[ $NATIVE != 0 ]]; then
        echo "building Rust: RUSTFLAGS='-C target-cpu=native' cargo build --release -p cardray-host (target dir $NATIVE_TARGET)" >&2
        (cd "$ROOT" && CARGO_TARGET_DIR=$NATIVE_TARGET RUSTFLAGS="-C target-cpu=native" \
            cargo build --release -p cardray-host) \
            || die "cargo build --release -p cardray-host with target-cpu=native failed"
    fi
fi
[[ -x $CARDRAY ]] || die "$CARDRAY is missing (build it, or leave NO_BUILD unset)"
[[ $NATIVE == 0 || -x $NATIVE_CARDRAY ]] || die "$NATIVE_CARDRAY is missing (build it, or leave NO_BUILD unset)"
[[ -z $BASELINE || -x $BASELINE ]] || die "BASELINE=$BASELINE is not an executable"

# ---- commands ---------------------------------------------------------------------------
# The header's line: "// Render: povray +Icornell.pov +Ocornell-pov.png +W512 ... +WT1".
HEADER=$(grep -m1 '^// Render: povray ' "$POV") || die "$POV has no '// Render: povray ...' line"
read -r -a POV_ARGS <<<"${HEADER#// Render: povray }"
ARGS=()
for a in "${POV_ARGS[@]}"; do
    case $a in
        +I*) ARGS+=("+I$POV") ;;
        +O*) ARGS+=("+O$TMP/cornell-pov.png") ;;
        +WT*) ;;
        *) ARGS+=("$a") ;;
    esac
done
ARGS+=("+WT$THREADS")
POV_CMD="povray ${ARGS[*]@Q} 2>/dev/null"
RUST_CMD="'$CARDRAY' render '$SCENE' -o '$TMP/cornell.png' --threads $THREADS 2>/dev/null"
NAMES=("POV-Ray $(povray --version 2>&1 | grep -m1 -o 'POV-Ray [0-9.]*' | cut -d' ' -f2), cornell.pov" "cardray render cornell.toml, f64")
CMDS=("$POV_CMD" "$RUST_CMD")
if [[ $NATIVE != 0 ]]; then
    NAMES+=("cardray, f64, target-cpu=native")
    CMDS+=("'$NATIVE_CARDRAY' render '$SCENE' -o '$TMP/cornell-native.png' --threads $THREADS 2>/dev/null")
fi
if [[ -n ${PORTABLE:-} ]]; then
    NAMES+=("cardray, f64, CARDRAY_SIMD=portable")
    CMDS+=("CARDRAY_SIMD=portable '$CARDRAY' render '$SCENE' -o '$TMP/cornell-portable.png' --threads $THREADS 2>/dev/null")
fi
if [[ -n $BASELINE ]]; then
    NAMES+=("baseline cardray, f64")
    CMDS+=("'$BASELINE' render '$SCENE' -o '$TMP/cornell-baseline.png' --threads $THREADS 2>/dev/null")
fi

echo "checking that both render: ${CMDS[0]}" >&2
bash -c "${CMDS[0]}" || die "POV-Ray failed on $POV"
for ((i = 1; i < ${#CMDS[@]}; i++)); do
    bash -c "${CMDS[$i]}" || die "${NAMES[$i]} failed on $SCENE"
done
# Every cardray build must make the same picture.
for other in "$TMP"/cornell-native.png "$TMP"/cornell-portable.png "$TMP"/cornell-baseline.png; do
    [[ ! -f $other ]] || cmp -s "$TMP/cornell.png" "$other" || die "$other differs from $TMP/cornell.png"
done

# ---- timing -----------------------------------------------------------------------------
# Wall time (median) and CPU time (user + system, mean): on a loaded machine the CPU time is
# the steadier figure, and with the same thread count both say the same when it is idle.
WALL=()
CPU=()
if command -v hyperfine >/dev/null && [[ -z ${NO_HYPERFINE:-} ]]; then
    TOOL="hyperfine $(hyperfine --version | cut -d' ' -f2), --warmup $WARMUP --runs $RUNS"
    args=()
    for i in "${!CMDS[@]}"; do args+=(--command-name "${NAMES[$i]}" "${CMDS[$i]}"); done
    hyperfine --warmup "$WARMUP" --runs "$RUNS" --export-json "$OUT/bench-vs-povray.json" \
        --export-csv "$TMP/hf.csv" "${args[@]}" >&2 || die "hyperfine failed"
    # CSV columns: command,mean,stddev,median,user,system,min,max (seconds).
    while IFS= read -r line; do
        WALL+=("$(awk -F, '{ printf "%.2f", $(NF-4) }' <<<"$line")")
        CPU+=("$(awk -F, '{ printf "%.2f", $(NF-3) + $(NF-2) }' <<<"$line")")
    done < <(tail -n +2 "$TMP/hf.csv")
else
    TOOL="bash loop, $RUNS runs: median wall, mean user + system"
    TIMEFORMAT='%R %U %S'
    for i in "${!CMDS[@]}"; do
        echo "timing: ${NAMES[$i]}" >&2
        : >"$TMP/times"
        for ((r = 0; r < RUNS; r++)); do
            { time bash -c "${CMDS[$i]}" >/dev/null; } 2>>"$TMP/times" || die "'${CMDS[$i]}' failed"
        done
        WALL+=("$(awk '{ print $1 }' "$TMP/times" | sort -n | awk '{ a[NR] = $1 }
            END { m = (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2; printf "%.2f", m }')")
        CPU+=("$(awk '{ s += $2 + $3 } END { printf "%.2f", s / NR }' "$TMP/times")")
    done
fi
[[ ${#WALL[@]} -eq ${#CMDS[@]} ]] || die "timing produced ${#WALL[@]} results for ${#CMDS[@]} commands"

# ---- report -----------------------------------------------------------------------------
MODEL=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//')
[[ -n $MODEL ]] || MODEL=unknown
speedup() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
{
    echo "# cardray vs POV-Ray 3.7: the Cornell box, whole-process time"
    echo
    echo "- date: $(date '+%Y-%m-%d %H:%M:%S %Z')"
    echo "- machine: $(uname -m), $MODEL, nproc $(nproc)"
    echo "- load average at the end: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"
    echo "- scenes: examples/scenes/cornell.toml and \$SHARED/reference/cornell.pov, 512x512, 16 jittered camera rays a pixel, 4x4 area light samples; $THREADS threads each"
    echo "- POV-Ray: povray ${ARGS[*]}"
    echo "- cardray's lanes: the best this CPU has ($(grep -qw avx2 /proc/cpuinfo 2>/dev/null && echo "AVX2" || echo "no AVX2: portable"), found at run time)"
    echo "- timing: $TOOL"
    echo
    echo "| command | wall s (median) | CPU s (user + sys) | POV-Ray / this, wall | POV-Ray / this, CPU |"
    echo "|---|---:|---:|---:|---:|"
    for i in "${!NAMES[@]}"; do
        echo "| ${NAMES[$i]} | ${WALL[$i]} | ${CPU[$i]} | $(speedup "${WALL[0]}" "${WALL[$i]}") | $(speedup "${CPU[0]}" "${CPU[$i]}") |"
    done
} >"$REPORT"

sed -n '1,/^| command/{/^| command/!p}' "$REPORT"
printf '%-36s %12s %12s %12s %12s\n' "command" "wall s" "CPU s" "x wall" "x CPU"
for i in "${!NAMES[@]}"; do
    printf '%-36s %12s %12s %12s %12s\n' "${NAMES[$i]}" "${WALL[$i]}" "${CPU[$i]}" \
        "$(speedup "${WALL[0]}" "${WALL[$i]}")" "$(speedup "${CPU[0]}" "${CPU[$i]}")"
done
echo "(x: POV-Ray's time over this one's; written to ${REPORT#"$ROOT"/})"
