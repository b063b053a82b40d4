#!/usr/bin/env bash
# bench-vs-c.sh: whole-process wall time of the reference C minray against `cardray render`
# (f64 and f32) on the listing's scene, 512x512 depth 3, in one run on one machine; checks
# that the f64 picture equals the C program's byte for byte (the C built without FMA
# contraction: see the build step).
#
# Usage: scripts/bench-vs-c.sh            (from anywhere inside the repository)
# Environment:
#   SHARED=DIR            where reference/minray.c lives        (default: <repo>/../shared)
#   OUT=DIR               C binary and the markdown report       (default: <repo>/bench-results)
#   CARGO_TARGET_DIR=DIR  cargo's target directory               (default: <repo>/target)
#   RUNS=N WARMUP=N       runs per command (default 10) and hyperfine warm-up runs (default 2)
#   C_ONLY=1              skip the Rust build and commands (tests the C half alone)
#   NO_BUILD=1            use the release binary as it is (no cargo build)
#   NO_HYPERFINE=1        use the bash loop even if hyperfine is installed
#   NATIVE=0              skip the second build with RUSTFLAGS="-C target-cpu=native"
#                         (the C is built with -march=native; default: build and time both)
#   NATIVE_TARGET_DIR=DIR cargo's target directory for that build (default: <repo>/target-native)
#   BASELINE=BIN          also time this cardray binary (say, a copy of the release binary
#                         before a change: before and after side by side in one run)
#   PORTABLE=1            also time the release binary with CARDRAY_SIMD=portable (wide's
#                         SSE2 lanes, the fallback when the CPU has no AVX2; by default the
#                         binary runs the fastest lanes its CPU has, found at run time)
set -euo pipefail

die() {
    echo "bench-vs-c: error: $*" >&2
    exit 1
}

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SHARED=${SHARED:-$ROOT/../shared}
OUT=${OUT:-$ROOT/bench-results}
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
RUNS=${RUNS:-10}
WARMUP=${WARMUP:-2}
C_SRC=$SHARED/reference/minray.c
SCENE=$ROOT/examples/scenes/minray.h
CARDRAY=$TARGET/release/cardray
NATIVE=${NATIVE:-1}
NATIVE_TARGET=${NATIVE_TARGET_DIR:-$ROOT/target-native}
NATIVE_CARDRAY=$NATIVE_TARGET/release/cardray
BASELINE=${BASELINE:-}
REPORT=$OUT/bench-vs-c.md

mkdir -p "$OUT"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/bench-vs-c.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

# ---- build ------------------------------------------------------------------------------
[[ -f $C_SRC ]] || die "C reference not found at $C_SRC (set SHARED=... to the directory holding reference/minray.c)"
command -v cc >/dev/null || die "no C compiler: 'cc' is not on PATH"
echo "building C:    cc -O3 -march=native -o $OUT/minray-c $C_SRC -lm" >&2
cc -O3 -march=native -o "$OUT/minray-c" "$C_SRC" -lm || die "cc failed to build $C_SRC"
# With -march=native on an FMA-capable CPU, GCC fuses a*b+c into one rounding
# (-ffp-contract=fast is its default), which changes some pixels. The strict-IEEE build is
# the one cardray's f64 must equal byte for byte; it is timed too.
echo "building C:    cc -O3 -march=native -ffp-contract=off -o $OUT/minray-c-nofma $C_SRC -lm" >&2
cc -O3 -march=native -ffp-contract=off -o "$OUT/minray-c-nofma" "$C_SRC" -lm \
    || die "cc failed to build $C_SRC with -ffp-contract=off"
# The listing prints 786k ASCII lines with printf; the oracle (same algorithm, scene from
# the header) writes binary P6 with putchar, so it shows what the C costs without printf.
ORACLE_SRC="$(dirname "$C_SRC")/minray_oracle.c"
echo "building C:    cc -O3 -march=native -ffp-contract=off -DSCENE=... -o $OUT/oracle-c $ORACLE_SRC -lm" >&2
cc -O3 -march=native -ffp-contract=off -DSCENE="\"$SCENE\"" -o "$OUT/oracle-c" "$ORACLE_SRC" -lm \
    || die "cc failed to build $ORACLE_SRC"

if [[ -z ${C_ONLY:-} && -n ${NO_BUILD:-} ]]; then
    [[ -x $CARDRAY ]] || die "$CARDRAY is missing (build it, or leave NO_BUILD unset)"
elif [[ -z ${C_ONLY:-} ]]; then
    command -v cargo >/dev/null || die "'cargo' is not on PATH"
    echo "building Rust: cargo build --release -p cardray-host (target dir $TARGET)" >&2
    (cd "$ROOT" && CARGO_TARGET_DIR=$TARGET cargo build --release -p cardray-host) \
        || die "cargo build --release -p cardray-host failed"
    [[ -x $CARDRAY ]] || die "cargo built, but $CARDRAY is missing"
    if [[ $NATIVE != 0 ]]; then
        # Rust never contracts a * b + c into an FMA, so this build keeps the bytes (the
        # check below proves it for this picture); it only gets wider registers (AVX2).
        echo "building Rust: RUSTFLAGS='-C target-cpu=native' cargo build --release -p cardray-host (target dir $NATIVE_TARGET)" >&2
        (cd "$ROOT" && CARGO_TARGET_DIR=$NATIVE_TARGET RUSTFLAGS="-C target-cpu=native" \
            cargo build --release -p cardray-host) \
            || die "cargo build --release -p cardray-host with target-cpu=native failed"
        [[ -x $NATIVE_CARDRAY ]] || die "cargo built, but $NATIVE_CARDRAY is missing"
    fi
fi
if [[ -z ${C_ONLY:-} && $NATIVE != 0 && ! -x $NATIVE_CARDRAY ]]; then
    die "$NATIVE_CARDRAY is missing (build it, leave NO_BUILD unset, or set NATIVE=0)"
fi
[[ -z $BASELINE || -x $BASELINE ]] || die "BASELINE=$BASELINE is not an executable"

# ---- commands ---------------------------------------------------------------------------
NAMES=("C minray (cc -O3 -march=native)" "C minray (+ -ffp-contract=off)"
    "C oracle, binary output (-ffp-contract=off)")
CMDS=("'$OUT/minray-c' > /dev/null" "'$OUT/minray-c-nofma' > /dev/null"
    "'$OUT/oracle-c' > /dev/null")
if [[ -z ${C_ONLY:-} ]]; then
    NAMES+=("cardray render, f64" "cardray render, f32")
    CMDS+=("'$CARDRAY' render '$SCENE' -o '$TMP/out.ppm'"
        "'$CARDRAY' render '$SCENE' -o '$TMP/out.ppm' --real f32")
    if [[ $NATIVE != 0 ]]; then
        NAMES+=("cardray render, f64, target-cpu=native" "cardray render, f32, target-cpu=native")
        CMDS+=("'$NATIVE_CARDRAY' render '$SCENE' -o '$TMP/out.ppm'"
            "'$NATIVE_CARDRAY' render '$SCENE' -o '$TMP/out.ppm' --real f32")
    fi
    if [[ -n ${PORTABLE:-} ]]; then
        NAMES+=("cardray render, f64, CARDRAY_SIMD=portable" "cardray render, f32, CARDRAY_SIMD=portable")
        CMDS+=("CARDRAY_SIMD=portable '$CARDRAY' render '$SCENE' -o '$TMP/out.ppm'"
            "CARDRAY_SIMD=portable '$CARDRAY' render '$SCENE' -o '$TMP/out.ppm' --real f32")
    fi
    if [[ -n $BASELINE ]]; then
        NAMES+=("baseline cardray, f64" "baseline cardray, f32")
        CMDS+=("'$BASELINE' render '$SCENE' -o '$TMP/out.ppm'"
            "'$BASELINE' render '$SCENE' -o '$TMP/out.ppm' --real f32")
    fi
fi

# ---- same picture? ----------------------------------------------------------------------
# minray prints "512 512", then one "r g b" line per pixel (%.0f, unclamped); clamp to
# 0..255 and write the bytes a P6 file would hold after its header.
c_text_to_bytes() {
    if command -v python3 >/dev/null; then
        python3 - "$1" "$2" <<'PY'
import sys
words = open(sys.argv[1], "rb").read().split()
w, h, vals = int(words[0]), int(words[1]), words[2:]
if len(vals) != w * h * 3:
    sys.exit(f"C output: expected {w * h * 3} numbers, got {len(vals)}")
open(sys.argv[2], "wb").write(bytes(min(255, max(0, int(float(v)))) for v in vals))
PY
    else
        LC_ALL=C awk 'NR > 1 { for (i = 1; i <= 3; i++) { v = $i + 0; if (v < 0) v = 0;
            if (v > 255) v = 255; printf "%c", v } }' "$1" >"$2"
    fi
}

# ppm_pixels IN OUT: the pixel bytes of a P6 file whose header is "P6\n512 512\n255\n".
ppm_pixels() {
    local header
    header=$(head -n 3 "$1" | tr '\n' ' ')
    [[ $header == "P6 512 512 255 " ]] || die "$1: unexpected PPM header '$header'"
    tail -n +4 "$1" >"$2"
}

# differ A B: "yes", or "no (N bytes differ)".
differ() {
    local n
    if cmp -s "$1" "$2"; then echo yes; return; fi
    n=$(cmp -l "$1" "$2" | wc -l)
    if [[ $n -eq 1 ]]; then echo "no (1 byte differs)"; else echo "no ($n bytes differ)"; fi
}

for c in minray-c minray-c-nofma; do
    "$OUT/$c" >"$TMP/$c.txt" || die "$OUT/$c failed"
    c_text_to_bytes "$TMP/$c.txt" "$TMP/$c.rgb" || die "could not convert the output of $c to bytes"
done
IDENT="n/a (C_ONLY)"
DETAIL="C -march=native vs C -ffp-contract=off: $(differ "$TMP/minray-c.rgb" "$TMP/minray-c-nofma.rgb")"
if [[ -z ${C_ONLY:-} ]]; then
    for real in f64 f32; do
        "$CARDRAY" render "$SCENE" -o "$TMP/$real.ppm" --real "$real" \
            || die "'cardray render $SCENE -o ... --real $real' failed"
        ppm_pixels "$TMP/$real.ppm" "$TMP/$real.rgb"
    done
    IDENT=$(differ "$TMP/minray-c-nofma.rgb" "$TMP/f64.rgb")
    # Every lane set the CPU runs makes the same bytes (the tests check it too).
    for simd in scalar portable; do
        for real in f64 f32; do
            CARDRAY_SIMD=$simd "$CARDRAY" render "$SCENE" -o "$TMP/$simd-$real.ppm" --real "$real" \
                || die "'CARDRAY_SIMD=$simd cardray render $SCENE -o ... --real $real' failed"
            cmp -s "$TMP/$real.ppm" "$TMP/$simd-$real.ppm" \
                || die "CARDRAY_SIMD=$simd makes another $real picture than the default lanes"
        done
    done
    DETAIL="cardray f64 vs C -march=native (FMA-contracted): $(differ "$TMP/minray-c.rgb" "$TMP/f64.rgb")
cardray f32 vs C -ffp-contract=off: $(differ "$TMP/minray-c-nofma.rgb" "$TMP/f32.rgb") (f32 is not meant to match)
$DETAIL"
    if [[ $NATIVE != 0 ]]; then
        for real in f64 f32; do
            "$NATIVE_CARDRAY" render "$SCENE" -o "$TMP/native-$real.ppm" --real "$real" \
                || die "'$NATIVE_CARDRAY render $SCENE -o ... --real $real' failed"
            ppm_pixels "$TMP/native-$real.ppm" "$TMP/native-$real.rgb"
        done
        NATIVE_IDENT=$(differ "$TMP/minray-c-nofma.rgb" "$TMP/native-f64.rgb")
        DETAIL="cardray f64 built with target-cpu=native vs C -ffp-contract=off: $NATIVE_IDENT
cardray f32 built with target-cpu=native vs the portable build's f32: $(differ "$TMP/f32.rgb" "$TMP/native-f32.rgb")
$DETAIL"
        [[ $NATIVE_IDENT == yes ]] || IDENT="$IDENT; target-cpu=native build: $NATIVE_IDENT"
    fi
fi

# ---- timing -----------------------------------------------------------------------------
MEDIANS=()
# CPU time (user + system, mean): on a loaded machine the steadier figure for the
# single-threaded C; cardray's spans its threads.
CPUS=()
if command -v hyperfine >/dev/null && [[ -z ${NO_HYPERFINE:-} ]]; then
    TOOL="hyperfine $(hyperfine --version | cut -d' ' -f2), --warmup $WARMUP --runs $RUNS, median"
    args=()
    for i in "${!CMDS[@]}"; do args+=(--command-name "${NAMES[$i]}" "${CMDS[$i]}"); done
    hyperfine --warmup "$WARMUP" --runs "$RUNS" --export-json "$OUT/bench-vs-c.json" \
        --export-csv "$TMP/hf.csv" "${args[@]}" >&2 || die "hyperfine failed"
    # CSV columns: command,mean,stddev,median,user,system,min,max (seconds); names have
    # commas, so read the median from the end of each row.
    while IFS= read -r line; do
        MEDIANS+=("$(awk -F, '{ printf "%.1f", $(NF-4) * 1000 }' <<<"$line")")
        CPUS+=("$(awk -F, '{ printf "%.1f", ($(NF-3) + $(NF-2)) * 1000 }' <<<"$line")")
    done < <(tail -n +2 "$TMP/hf.csv")
else
    TOOL="bash loop, $RUNS runs, median of date +%s%N deltas"
    for i in "${!CMDS[@]}"; do
        echo "timing: ${NAMES[$i]}" >&2
        times=()
        : >"$TMP/cpu"
        TIMEFORMAT='%U %S'
        for ((r = 0; r < RUNS; r++)); do
            t0=$(date +%s%N)
            { time bash -c "${CMDS[$i]}"; } 2>>"$TMP/cpu" || die "'${CMDS[$i]}' failed"
            t1=$(date +%s%N)
            times+=($(((t1 - t0) / 1000)))
        done
        CPUS+=("$(awk '{ s += $1 + $2 } END { printf "%.1f", s / NR * 1000 }' "$TMP/cpu")")
        MEDIANS+=("$(printf '%s\n' "${times[@]}" | sort -n | awk '{ a[NR] = $1 }
            END { m = (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2;
                  printf "%.1f", m / 1000 }')")
    done
fi
speedup() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
[[ ${#MEDIANS[@]} -eq ${#CMDS[@]} ]] || die "timing produced ${#MEDIANS[@]} medians for ${#CMDS[@]} commands"

# ---- report -----------------------------------------------------------------------------
CPU=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//')
[[ -n $CPU ]] || CPU=unknown
{
    echo "# cardray vs C minray: whole-process wall time"
    echo
    echo "- date: $(date '+%Y-%m-%d %H:%M:%S %Z')"
    echo "- machine: $(uname -m), $CPU, nproc $(nproc)"
    echo "- load average at the end: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"
    echo "- scene: examples/scenes/minray.h (512x512, depth 3, listing constants)"
    echo "- cardray's lanes: the best this CPU has ($(grep -qw avx2 /proc/cpuinfo 2>/dev/null && echo "AVX2" || echo "no AVX2: portable"), found at run time)"
    echo "- timing: $TOOL"
    echo
    echo "| command | median ms | ratio vs C | C (-ffp-contract=off) / this, wall | CPU ms (user + sys) | C (-ffp-contract=off) / this, CPU |"
    echo "|---|---:|---:|---:|---:|---:|"
    for i in "${!NAMES[@]}"; do
        ratio=$(awk -v a="${MEDIANS[$i]}" -v c="${MEDIANS[0]}" 'BEGIN { printf "%.2f", a / c }')
        echo "| ${NAMES[$i]} | ${MEDIANS[$i]} | $ratio | $(speedup "${MEDIANS[1]}" "${MEDIANS[$i]}") | ${CPUS[$i]} | $(speedup "${CPUS[1]}" "${CPUS[$i]}") |"
    done
    echo
    echo "pictures identical: $IDENT (cardray f64 vs C built with -ffp-contract=off)"
    echo
    sed 's/^/- /' <<<"$DETAIL"
} >"$REPORT"

# The terminal table: the markdown table without its pipes.
sed -n '1,/^| command/{/^| command/!p}' "$REPORT"
{
    printf '%-46s %10s %10s %8s %10s %8s\n' "command" "median ms" "ratio vs C" "x wall" "CPU ms" "x CPU"
    for i in "${!NAMES[@]}"; do
        ratio=$(awk -v a="${MEDIANS[$i]}" -v c="${MEDIANS[0]}" 'BEGIN { printf "%.2f", a / c }')
        printf '%-46s %10s %10s %8s %10s %8s\n' "${NAMES[$i]}" "${MEDIANS[$i]}" "$ratio" \
            "$(speedup "${MEDIANS[1]}" "${MEDIANS[$i]}")" "${CPUS[$i]}" "$(speedup "${CPUS[1]}" "${CPUS[$i]}")"
    done
    echo "(x: the time of C minray built with -ffp-contract=off over this one's)"
}
echo
echo "pictures identical: $IDENT (cardray f64 vs C built with -ffp-contract=off)"
sed 's/^/  /' <<<"$DETAIL"
echo "(written to ${REPORT#"$ROOT"/})"
