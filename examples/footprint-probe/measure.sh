#!/usr/bin/env bash
# Builds the footprint probe with every primitive, with none (sphere and plane only) and
# with each one alone, for the Cortex-M4F and the Cortex-M0, and prints the flash (.text +
# .rodata + .ARM.exidx) of each build as a Markdown table.
#
#   examples/footprint-probe/measure.sh [EXTRA_FEATURE_SET...]
#
# Each EXTRA_FEATURE_SET is a comma-separated list (`shape-box,shape-polygon`, what
# `cardray analyze` prints for the Cornell box). Builds go to $CARGO_TARGET_DIR (default
# target/ beside this script).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cd "$here"
size_tool=$(command -v llvm-size || command -v rust-size || true)
[[ -n $size_tool ]] || { echo "measure.sh: needs llvm-size or rust-size" >&2; exit 1; }
target_dir=${CARGO_TARGET_DIR:-$here/target}

sets=(all "" shape-cylinder shape-cone shape-box shape-triangle shape-polygon "$@")
flash() { # TARGET FEATURES
  local args=(build --quiet --release --target "$1")
  [[ -n $2 ]] && args+=(--features "$2")
  cargo "${args[@]}"
  "$size_tool" -A "$target_dir/$1/release/cardray-footprint-probe" |
    awk '$1 ~ /^\.(text|rodata|ARM\.exidx|data)$/ { s += $2 } END { print s }'
}
declare -A base
for t in thumbv7em-none-eabihf thumbv6m-none-eabi; do base[$t]=$(flash "$t" all); done
echo "| core features | M4F flash (bytes) | saved vs all | M0 flash (bytes) | saved vs all |"
echo "|---|---|---|---|---|"
for s in "${sets[@]}"; do
  row="| ${s:-none (sphere, plane)} "
  for t in thumbv7em-none-eabihf thumbv6m-none-eabi; do
    b=$(flash "$t" "$s")
    row+="| $b | $(( base[$t] - b )) "
  done
  echo "$row|"
done
