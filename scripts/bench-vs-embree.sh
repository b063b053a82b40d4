#!/usr/bin/env bash
# bench-vs-embree.sh: the acceleration anchor. Embree 3 (../shared/reference/embree_rays.c:
# one camera ray a pixel, one shadow ray a hit, one thread, rtcIntersect1/rtcOccluded1)
# against `cardray bench-rays` (the same workload in Rust) for every acceleration structure
# cardray builds, on the same mesh, in one run on one machine: the mesh as it is (SUBDIV 0)
# and split 1 -> 4 SUBDIV times (4 for the bunny: 3,674 * 4^4 = 940,544 triangles).
#
# Usage: scripts/bench-vs-embree.sh [MESH.obj] [SIZE]
#   MESH  default examples/models/bunny.obj, else ../shared/data/bunny.obj
#   SIZE  picture side in pixels (SIZE x SIZE camera rays), default 512
# Environment:
#   EMBREE_RAYS_C=FILE    the C program       (default: <repo>/../shared/reference/embree_rays.c)
#   SUBDIV=S              the large run's subdivision (default 4)
#   ACCELS="bvh kd ..."   cardray's structures (default: every one but none)
#   CARGO_TARGET_DIR=DIR  cargo's target directory (default: <repo>/target)
#   NO_BUILD=1            use target/release/cardray as it is (no cargo build)
#   EMBREE_ONLY=1         run the Embree half alone
#   CHECK_HITS=1          fail unless every structure's hits are within 0.1 % of Embree's (CI)
#
# Needs Debian's libembree-dev (Embree 3 headers and libembree3) and a C compiler; it
# installs nothing. A structure cardray does not build yet (its run fails with "not built
# in") is skipped with a note; a missing `bench-rays` subcommand skips cardray's half.
set -euo pipefail

die() {
    echo "bench-vs-embree: error: $*" >&2
    exit 1
}
note() { echo "bench-vs-embree: $*" >&2; }

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
CARDRAY=$TARGET/release/cardray
C_SRC=${EMBREE_RAYS_C:-$ROOT/../shared/reference/embree_rays.c}
SUBDIV=${SUBDIV:-4}
ACCELS=${ACCELS:-"bvh grid bsp kd bih"}

if [[ $# -ge 1 ]]; then
    MESH=$1
elif [[ -f $ROOT/examples/models/bunny.obj ]]; then
    MESH=$ROOT/examples/models/bunny.obj
else
    MESH=$ROOT/../shared/data/bunny.obj
fi
SIZE=${2:-512}
[[ -f $MESH ]] || die "mesh not found: $MESH"
[[ $SIZE =~ ^[1-9][0-9]*$ ]] || die "SIZE must be a positive integer, not '$SIZE'"
[[ $SUBDIV =~ ^[0-9]+$ ]] || die "SUBDIV must be a non-negative integer, not '$SUBDIV'"

# ---- what is needed ---------------------------------------------------------------------
[[ -f $C_SRC ]] || die "the C program is not at $C_SRC (set EMBREE_RAYS_C=path/to/embree_rays.c)"
command -v cc >/dev/null || die "no C compiler: 'cc' is not on PATH"
if ! [[ -f /usr/include/embree3/rtcore.h ]] &&
    ! dpkg-query -W -f='${Status}' libembree-dev 2>/dev/null | grep -q 'install ok installed'; then
    die "Embree 3 is missing: install Debian's libembree-dev (apt-get install -y libembree-dev)"
fi

TMP=$(mktemp -d "${TMPDIR:-/tmp}/bench-vs-embree.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
note "building: cc -O3 -o \$tmp/embree_rays $C_SRC -lembree3 -lm"
cc -O3 -o "$TMP/embree_rays" "$C_SRC" -lembree3 -lm || die "cc failed to build $C_SRC"

CARDRAY_OK=
if [[ -z ${EMBREE_ONLY:-} ]]; then
    if [[ -z ${NO_BUILD:-} ]]; then
        command -v cargo >/dev/null || die "'cargo' is not on PATH"
        note "building: cargo build --release -p cardray-host (target dir $TARGET)"
        (cd "$ROOT" && CARGO_TARGET_DIR=$TARGET cargo build --release -p cardray-host) ||
            die "cargo build --release -p cardray-host failed"
    fi
    if [[ ! -x $CARDRAY ]]; then
        note "no $CARDRAY: cardray's half is skipped (build it, or unset NO_BUILD)"
    elif ! "$CARDRAY" bench-rays --help >/dev/null 2>&1; then
        note "this cardray has no 'bench-rays' subcommand (host/src/bench_rays.rs not merged yet): cardray's half is skipped"
    else
        CARDRAY_OK=1
    fi
fi

# ---- machine ----------------------------------------------------------------------------
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)
echo "machine: $(nproc) cores, ${cpu:-unknown CPU}"
echo "date:    $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "mesh:    $MESH, ${SIZE}x$SIZE camera rays (+ one shadow ray a hit), 1 thread"
echo

# A `key=value` field of a result line ("" if absent).
field() { sed -n "s/.*[[:space:]]$2=\([^[:space:]]*\).*/\1/p" <<<" $1" | head -n 1; }

declare -A HITS RATE TRIS
run() { # name subdiv command...
    local name=$1 s=$2 out
    shift 2
    if ! out=$("$@" 2>"$TMP/err"); then
        if grep -qi 'not built in\|unsupported' "$TMP/err"; then
            echo "$name subdiv=$s: skipped: $(tr '\n' ' ' <"$TMP/err")"
        else
            echo "$name subdiv=$s: FAILED: $(tr '\n' ' ' <"$TMP/err")"
        fi
        return 0
    fi
    out=$(grep -m1 'hits=' <<<"$out" || echo "$out")
    echo "$name subdiv=$s: $out"
    HITS[$name,$s]=$(field "$out" hits)
    RATE[$name,$s]=$(field "$out" Mrays_per_s)
    TRIS[$name,$s]=$(field "$out" triangles)
}

for s in 0 "$SUBDIV"; do
    run embree3 "$s" "$TMP/embree_rays" "$MESH" "$SIZE" "$s"
    if [[ -n $CARDRAY_OK ]]; then
        for a in $ACCELS; do
            run "cardray-$a" "$s" "$CARDRAY" bench-rays "$MESH" --size "$SIZE" --accel "$a" --subdiv "$s"
        done
    fi
done

# ---- summary ----------------------------------------------------------------------------
echo
echo "summary (rates in Mrays/s, primary + shadow; ratio = cardray / Embree):"
names=(embree3)
if [[ -n $CARDRAY_OK ]]; then
    for a in $ACCELS; do names+=("cardray-$a"); done
fi
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "" || b == "" || b == 0) print "-"; else printf "%.3f", a / b }'; }
pct() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "" || b == "" || b == 0) print "-"; else printf "%+.3f %%", 100 * (a - b) / b }'; }
fmt='%-13s %6s %10s %8s %12s %8s %14s %18s\n'
# shellcheck disable=SC2059
printf "$fmt" structure subdiv triangles hits "hits vs E." Mrays/s "cardray/Embree" "drop subdiv 0->$SUBDIV"
for n in "${names[@]}"; do
    for s in 0 "$SUBDIV"; do
        [[ -n ${RATE[$n,$s]:-} ]] || continue
        drop=-
        if [[ $s != 0 && -n ${RATE[$n,0]:-} ]]; then
            drop="$(ratio "${RATE[$n,0]}" "${RATE[$n,$s]}")x slower"
        fi
        cmp=-
        [[ $n == embree3 ]] || cmp=$(ratio "${RATE[$n,$s]}" "${RATE[embree3,$s]:-}")
        hv=-
        [[ $n == embree3 ]] || hv=$(pct "${HITS[$n,$s]:-}" "${HITS[embree3,$s]:-}")
        # shellcheck disable=SC2059
        printf "$fmt" "$n" "$s" "${TRIS[$n,$s]:--}" "${HITS[$n,$s]:--}" "$hv" \
            "${RATE[$n,$s]}" "$cmp" "$drop"
    done
done
if [[ -z $CARDRAY_OK ]]; then
    echo "(cardray's half was not run: see the note above)"
fi

# CHECK_HITS=1 (CI): every cardray structure's hit count within 0.1 % of Embree's, else fail.
if [[ -n ${CHECK_HITS:-} ]]; then
    [[ -n $CARDRAY_OK ]] || die "CHECK_HITS=1 needs cardray's half"
    bad=0
    for a in $ACCELS; do
        for s in 0 "$SUBDIV"; do
            h=${HITS[cardray-$a,$s]:-} e=${HITS[embree3,$s]:-}
            [[ -n $h && -n $e ]] || { echo "no hit count for cardray-$a subdiv $s"; bad=1; continue; }
            if ! awk -v a="$h" -v b="$e" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.001 * b) }'; then
                echo "cardray-$a subdiv $s: $h hits, Embree $e: more than 0.1 % apart"
                bad=1
            fi
        done
    done
    ((bad == 0)) || die "hit counts differ from Embree's"
    echo "hit counts: every structure within 0.1 % of Embree's"
fi
