#!/usr/bin/env bash
# Builds the firmware for TARGET with SCENE baked in, runs it on the target's QEMU board,
# writes the picture to target/firmware/TARGET/SCENE.ppm (the repository's target/), prints
# the figures as `key: value` lines and checks the picture against `cardray render`.
#
#   examples/firmware/qemu.sh TARGET SCENE [SIZE]
#
# TARGET  thumbv6m-none-eabi (microbit), thumbv7m-none-eabi (lm3s6965evb),
#         thumbv7em-none-eabihf (mps2-an386, or mps2-an500 with BOARD) or
#         riscv32imac-unknown-none-elf (virt)
# SCENE   a name in examples/scenes (`minray` finds minray.h, else minray.toml) or a path
# SIZE    picture side in pixels (default 128)
#
# SCENE may be a minray scene (.h, or .toml without model) or a lecture scene (model = "phong").
#
# Environment: BOARD (thumbv7em-none-eabihf only: mps2-an386, the Cortex-M4F and the
# default, or mps2-an500, the Cortex-M7, built with -C target-cpu=cortex-m7 so f64 runs on
# its double-precision FPU; the picture goes to target/firmware/TARGET-mps2-an500/), REAL (number format: f32, the default, f64, q16.16 or q32.32), MATH (exact, the
# default, or fast: cardray::Fast<T>, which turns on the firmware's fast-math feature),
# HEIGHT (picture height; SIZE is then the width), DEPTH (default: the scene's), VARIANT
# (minray scenes: card or listing; default: the scene's, else listing), SAMPLING, SAMPLES
# and SEED (lecture scenes: centre, regular, jittered or adaptive; rays per axis; random
# seed; default: the scene's), FEATURES (more cargo features of the firmware: panic-never,
# libm-sqrt), COMPACT (1: the firmware's compact feature, less flash for a few more
# instructions, the default on thumbv6m-none-eabi and riscv32imac-unknown-none-elf; 0: off),
# ALL_SHAPES=1 (compile in every primitive, not only the scene's), PROFILE (release, the default, for speed, or small, opt-level s),
# ACCEL (lecture scenes with a mesh: the structure baked over its triangles, bvh or none;
# default: the scene's [render] accel, auto, which is the BVH for a mesh of 8 triangles or
# more), TIMEOUT (seconds for the QEMU run, default 600), QUIET=1 (no build output), HOST_PROFILE
# (cargo profile of the host `cardray` it compares with; default dev, which `cargo test`
# has already built: floating-point results do not depend on the optimisation level).
# Exit status: 0 when the picture equals the host's byte for byte, 1 when it differs or a
# step fails, 2 for bad arguments.
set -euo pipefail

usage() {
  sed -n '2,/^set -euo/p' "$0" | sed -e '/^set -euo/d' -e 's/^# \{0,1\}//' >&2
  exit 2
}
[[ $# -ge 2 && $# -le 3 ]] || usage
target=$1 scene=$2 size=${3:-128}
real=${REAL:-f32} math=${MATH:-exact} depth=${DEPTH:-} variant=${VARIANT:-} features=${FEATURES:-}
sampling=${SAMPLING:-} samples=${SAMPLES:-} seed=${SEED:-} height=${HEIGHT:-}
accel=${ACCEL:-}
timeout_s=${TIMEOUT:-600} profile=${PROFILE:-release}

here=$(cd "$(dirname "$0")" && pwd)
# The builds below run from two directories; a relative CARGO_TARGET_DIR means this one.
[[ -n ${CARGO_TARGET_DIR:-} ]] && export CARGO_TARGET_DIR=$(realpath -m "$CARGO_TARGET_DIR")
root=$(cd "$here/../.." && pwd)

case $target in
  thumbv6m-none-eabi | thumbv7m-none-eabi | thumbv7em-none-eabihf | riscv32imac-unknown-none-elf) ;;
  *) echo "qemu.sh: unknown target $target" >&2; usage ;;
esac
case $real in f32 | f64 | q16.16 | q32.32) ;;
  *) echo "qemu.sh: REAL must be f32, f64, q16.16 or q32.32" >&2; exit 2 ;;
esac
case $target in
  thumbv6m-none-eabi | riscv32imac-unknown-none-elf) compact=${COMPACT:-1} ;;
  *) compact=${COMPACT:-0} ;;
esac
case $compact in
  1) features=${features:+$features,}compact ;;
  0) ;;
  *) echo "qemu.sh: COMPACT must be 0 or 1" >&2; exit 2 ;;
esac
case $math in
  exact) ;;
  fast) features=${features:+$features,}fast-math ;;
  *) echo "qemu.sh: MATH must be exact or fast" >&2; exit 2 ;;
esac
board=${BOARD:-}
case $target:$board in
  *: | thumbv7em-none-eabihf:mps2-an386) ;;
  thumbv7em-none-eabihf:mps2-an500)
    # The M7's FPv5-D16 (double precision) is used only when the compiler is told the CPU.
    export CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS="-C target-cpu=cortex-m7"
    # ... and its VSQRT.F64 (FEATURES=libm-sqrt keeps libm's square roots, for comparison).
    features=${features:+$features,}vsqrt-f64
    export CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUNNER="qemu-system-arm -machine mps2-an500 \
-display none -monitor none -serial null -icount shift=0 \
-semihosting-config enable=on,target=native -kernel"
    ;;
  *) echo "qemu.sh: BOARD=$board: $target runs on its default board only (BOARD=mps2-an500 \
needs thumbv7em-none-eabihf)" >&2; exit 2 ;;
esac
export CARDRAY_BOARD=$board
[[ $size =~ ^[1-9][0-9]*$ ]] || { echo "qemu.sh: SIZE must be a positive number" >&2; exit 2; }
[[ -z $height || $height =~ ^[1-9][0-9]*$ ]] ||
  { echo "qemu.sh: HEIGHT must be a positive number" >&2; exit 2; }

# The scene file: a path, or a name in examples/scenes.
if [[ -f $scene ]]; then
  scene_path=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
elif [[ -f $root/examples/scenes/$scene.h ]]; then
  scene_path=$root/examples/scenes/$scene.h
elif [[ -f $root/examples/scenes/$scene.toml ]]; then
  scene_path=$root/examples/scenes/$scene.toml
else
  echo "qemu.sh: no scene $scene (looked for it as a path and in examples/scenes/)" >&2
  exit 2
fi
name=$(basename "${scene_path%.*}")

out_dir=$root/target/firmware/$target${board:+-$board}
mkdir -p "$out_dir"
# One run at a time: runs share the firmware's build directory (the scene is baked by the
# build script from the environment) and the output files.
exec 9>"$root/target/firmware/.qemu.sh.lock"
flock 9
ppm=$out_dir/$name.ppm
log=$out_dir/$name.log
host_ppm=$out_dir/$name.host.ppm

quiet=()
[[ -n ${QUIET:-} ]] && quiet=(--quiet)
host_profile=()
[[ ${HOST_PROFILE:-dev} != dev ]] && host_profile=(--profile "$HOST_PROFILE")
# Only the primitives the scene uses are compiled in (the core's shape-* features, from
# `cardray analyze --features-only`); ALL_SHAPES=1 keeps the default, every primitive.
if [[ -n ${ALL_SHAPES:-} ]]; then
  shapes=all
  feature_args=()
else
  shapes=$(cd "$root" && cargo run --quiet "${host_profile[@]}" -p cardray-host -- \
    analyze --features-only "$scene_path")
  # A baked mesh carries its structure: the BVH unless ACCEL=none.
  if [[ ,$shapes, == *,shape-mesh,* && ${accel:-auto} != none ]]; then
    shapes+=,accel-bvh
  fi
  features=$shapes${shapes:+${features:+,}}$features
  feature_args=(--no-default-features)
  shapes=${shapes:-none}
fi
[[ -n $features ]] && feature_args+=(--features "$features")

export CARDRAY_SCENE=$scene_path CARDRAY_SIZE=$size CARDRAY_HEIGHT=$height
export CARDRAY_REAL=$real CARDRAY_MATH=$math
export CARDRAY_DEPTH=$depth CARDRAY_VARIANT=$variant
export CARDRAY_ACCEL=$accel
export CARDRAY_SAMPLING=$sampling CARDRAY_SAMPLES=$samples CARDRAY_SEED=$seed

# Build, then run through the runner of .cargo/config.toml (the one place the QEMU command
# lines live); the build is done by then, so `cargo run` only starts QEMU.
(cd "$here" && cargo build "${quiet[@]}" --profile "$profile" --target "$target" "${feature_args[@]}")
elf=${CARGO_TARGET_DIR:-$here/target}/$target/$profile/cardray-firmware
set +e
(cd "$here" && timeout "$timeout_s" cargo run --quiet --profile "$profile" --target "$target" \
  "${feature_args[@]}" >"$ppm" 2>"$log")
status=$?
set -e
if [[ $status -ne 0 ]]; then
  cat "$log" >&2
  if [[ $status -eq 124 ]]; then
    echo "qemu.sh: the QEMU run timed out after ${timeout_s}s" >&2
  else
    echo "qemu.sh: the firmware exited with status $status" >&2
  fi
  exit 1
fi

# The firmware's own figures, then the image's sizes. Flash holds the code, the constants
# and the initial values of .data; RAM holds .data and .bss (the stack is measured apart).
echo "size: $size${height:+ x $height}"
echo "math: $math"
echo "profile: $profile"
echo "shape_features: $shapes"
grep -E "^[a-z_]+: " "$log"
# The firmware reports whole counts; the division (one decimal, rounded half up) is here.
awk -F': ' '$1 == "instructions" { i = $2 } $1 == "pixels" { p = $2 }
  END { if (p > 0) { t = i * 20; t = (t - t % p) / p; t = int((t + 1) / 2)
        printf "instructions_per_pixel: %d.%d\n", int(t / 10), t % 10 } }' "$log"
size_tool=$(command -v llvm-size || command -v rust-size || true)
if [[ -z $size_tool ]]; then
  echo "qemu.sh: no llvm-size or rust-size for the image sizes" >&2
  exit 1
fi
"$size_tool" -A "$elf" | awk '
  $1 ~ /^\.(vector_table|text|init|trap|rodata|eh_frame)/ { flash += $2 }
  $1 == ".data" { flash += $2; ram += $2 }
  $1 ~ /^\.(bss|uninit|heap)$/ { ram += $2 }
  END { printf "flash_bytes: %d\nram_bytes: %d\n", flash, ram }'
echo "ppm: ${ppm#"$root"/}"

# The same picture from the host.
render_args=(render "$scene_path" -o "$host_ppm" --real "$real" --math "$math" --quiet)
if [[ -n $height ]]; then
  render_args+=(--width "$size" --height "$height")
else
  render_args+=(--size "$size")
fi
[[ -n $depth ]] && render_args+=(--depth "$depth")
[[ -n $variant ]] && render_args+=(--minray-variant "$variant")
[[ -n $sampling ]] && render_args+=(--sampling "$sampling")
[[ -n $samples ]] && render_args+=(--samples "$samples")
[[ -n $seed ]] && render_args+=(--seed "$seed")
[[ -n $accel ]] && render_args+=(--accel "$accel")
(cd "$root" && cargo run "${quiet[@]}" "${host_profile[@]}" -p cardray-host -- "${render_args[@]}")
if cmp -s "$ppm" "$host_ppm"; then
  echo "matches_host: yes"
else
  echo "matches_host: no"
  cmp "$ppm" "$host_ppm" >&2 || true
  exit 1
fi
