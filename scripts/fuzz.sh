#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]: runs every cargo-fuzz target (fuzz/) for SECONDS each (default
# 60), one after the other in one process each, and prints the executions per target and in
# all. Installs the nightly toolchain and cargo-fuzz when missing. Seeds each target's
# corpus (fuzz/corpus/TARGET, kept between runs, never committed) from examples/ first.
#
# Environment: TARGETS="obj world_toml" runs only those; FUZZ_SANITIZER (default `none`:
# the readers are safe Rust, and without AddressSanitizer a target runs several times
# faster; `address` for the unsafe code of dependencies); FUZZ_ARGS, more libFuzzer
# options (`-max_len=65536`). Exits non-zero when a target crashed or timed out, after
# listing each artifact with the command that replays it.
set -euo pipefail

SECS="${1:-60}"
case "$SECS" in
'' | *[!0-9]*)
  echo "usage: scripts/fuzz.sh [SECONDS]  (SECONDS a whole number, default 60)" >&2
  exit 2
  ;;
esac

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
FUZZ="$ROOT/fuzz"
# Every target, in the order they run.
ALL_TARGETS=(minray_header minray_toml world_toml obj band)
read -r -a RUN_TARGETS <<<"${TARGETS:-${ALL_TARGETS[*]}}"
SANITIZER="${FUZZ_SANITIZER:-none}"
read -r -a EXTRA <<<"${FUZZ_ARGS:-}"

if ! rustup toolchain list | grep -q '^nightly'; then
  echo "installing the nightly toolchain (cargo-fuzz needs it)"
  rustup toolchain install nightly --profile minimal
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  echo "installing cargo-fuzz"
  cargo install cargo-fuzz --locked
fi

# Seeds: the example scenes (and a small mesh), copied in on every run; what the fuzzer
# finds stays in the corpus beside them.
seed_corpus() {
  local target="$1" dir="$FUZZ/corpus/$1" f
  mkdir -p "$dir"
  case "$target" in
  minray_header)
    cp "$ROOT"/examples/scenes/*.h "$dir"/
    ;;
  minray_toml)
    cp "$ROOT"/examples/scenes/*.toml "$dir"/
    ;;
  world_toml)
    # The scenes are read as fuzz/assets/scene.toml: the bunny becomes fuzz/assets/tiny.obj.
    for f in "$ROOT"/examples/scenes/*.toml; do
      sed 's#"\.\./models/bunny\.obj"#"tiny.obj"#' "$f" >"$dir/$(basename "$f")"
    done
    ;;
  obj)
    cp "$FUZZ/assets/tiny.obj" "$dir"/
    # The bunny's first 60 vertices and the faces among them (the whole file is 110 KB,
    # which would raise libFuzzer's input size for every input).
    awk '/^v /{n++; if (n <= 60) print; next}
         /^f /{ok=1; for (i = 2; i <= NF; i++) {split($i, a, "/"); if (a[1] > 60) ok=0}
               if (ok) print; next}
         /^#/{print}' "$ROOT/examples/models/bunny.obj" >"$dir/bunny-head.obj"
    ;;
  band)
    # Bands of two small renders, one of each renderer (rendered by this checkout's cardray).
    (cd "$ROOT" && cargo run --release -q -p cardray-host --bin cardray -- render \
      examples/scenes/minray.h --size 6 --band 1/3 -o "$dir/minray-1of3.band" -q &&
      cargo run --release -q -p cardray-host --bin cardray -- render \
      examples/scenes/cornell.toml --size 4 --band 0/2 -o "$dir/cornell-0of2.band" -q)
    ;;
  *)
    echo "no seeds for target $target" >&2
    ;;
  esac
}

cd "$FUZZ"
LOGS="$FUZZ/target/fuzz-logs"
mkdir -p "$LOGS"
echo "building ${RUN_TARGETS[*]} (sanitizer $SANITIZER, debug assertions on; log: $LOGS/build.log)"
for t in "${RUN_TARGETS[@]}"; do
  if ! cargo +nightly fuzz build --sanitizer "$SANITIZER" --debug-assertions "$t" >"$LOGS/build.log" 2>&1; then
    cat "$LOGS/build.log" >&2
    exit 1
  fi
done

STAMP="$LOGS/started"
touch "$STAMP"
total=0
failed=0
summary=()
for t in "${RUN_TARGETS[@]}"; do
  seed_corpus "$t"
  dict=()
  [ -f "$FUZZ/dict/$t.dict" ] && dict=("-dict=$FUZZ/dict/$t.dict")
  log="$LOGS/$t.log"
  echo "fuzzing $t for ${SECS}s (log: $log)"
  status=0
  cargo +nightly fuzz run --sanitizer "$SANITIZER" --debug-assertions "$t" "$FUZZ/corpus/$t" -- \
    -max_total_time="$SECS" -timeout=10 -print_final_stats=1 "${dict[@]}" "${EXTRA[@]}" \
    >"$log" 2>&1 || status=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  runs="${runs:-0}"
  total=$((total + runs))
  result="ok"
  if [ "$status" -ne 0 ]; then
    result="FAILED (exit $status)"
    failed=1
  fi
  summary+=("$(printf '%-14s %12s executions  %6s/s  %s' "$t" "$runs" "$((runs / (SECS > 0 ? SECS : 1)))" "$result")")
  echo "${summary[-1]}"
done

echo
echo "executions per target (${SECS}s each, sanitizer $SANITIZER):"
printf '  %s\n' "${summary[@]}"
echo "  total          $total executions"

artifacts=$(find "$FUZZ/artifacts" -type f -newer "$STAMP" 2>/dev/null || true)
if [ -n "$artifacts" ]; then
  echo
  echo "artifacts (crashes, timeouts, out-of-memory); replay each with:"
  for a in $artifacts; do
    t=$(basename "$(dirname "$a")")
    echo "  (cd fuzz && cargo +nightly fuzz run --sanitizer $SANITIZER --debug-assertions $t $a)"
  done
  failed=1
fi
exit "$failed"
