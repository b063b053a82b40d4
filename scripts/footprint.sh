#!/usr/bin/env bash
# Measures what cardray costs on each firmware target and writes docs/footprint.md.
#
#   scripts/footprint.sh            # about 25 minutes on the development machine
#
# Every figure comes from a run of examples/firmware/qemu.sh (QEMU with -icount shift=0, an
# in-guest instruction count, the stack painted and scanned, sizes from llvm-size), and
# every run's picture is checked byte for byte against `cardray render`; a mismatch stops
# the script. Environment: SIZE (default 128), LECTURE_SIZE (default 64), OUT (default
# docs/footprint.md), HOST_PROFILE (passed to qemu.sh: the host build it compares with;
# `release` reuses `cargo build --release`'s). The hand-written history of what each change
# cost, included as it is: docs/footprint-history.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
size=${SIZE:-128}
lecture_size=${LECTURE_SIZE:-64}
out=${OUT:-docs/footprint.md}
# The lecture renderer's scene: every primitive, two lights, one ray a pixel.
lecture=primitives
# QEMU_SH: another script with qemu.sh's interface (for testing this one).
qemu=${QEMU_SH:-examples/firmware/qemu.sh}
targets=(thumbv6m-none-eabi thumbv7m-none-eabi thumbv7em-none-eabihf riscv32imac-unknown-none-elf)
declare -A board=([thumbv6m-none-eabi]="micro:bit, Cortex-M0"
  [thumbv7m-none-eabi]="LM3S6965, Cortex-M3" [thumbv7em-none-eabihf]="MPS2-AN386, Cortex-M4F"
  [riscv32imac-unknown-none-elf]="virt, RV32IMAC")
declare -A float=([thumbv6m-none-eabi]="soft" [thumbv7m-none-eabi]="soft"
  [thumbv7em-none-eabihf]="FPU (f32)" [riscv32imac-unknown-none-elf]="soft")

# measure KEY [VAR=VALUE ...] TARGET [SIZE [SCENE]]: runs qemu.sh, keeps its key: value
# lines as fig[KEY.name].
declare -A fig
measure() {
  local key=$1
  shift
  local envs=()
  while [[ $1 == *=* ]]; do envs+=("$1"); shift; done
  local target=$1 n=${2:-$size} scene=${3:-minray}
  printf '%-44s' "$key" >&2
  local output
  if ! output=$(env QUIET=1 "${envs[@]}" "$qemu" "$target" "$scene" "$n" 2>&1); then
    echo >&2
    echo "$output" >&2
    echo "footprint.sh: $key failed" >&2
    exit 1
  fi
  while IFS=': ' read -r name value; do
    [[ -n $name ]] && fig[$key.$name]=$value
  done < <(grep -E '^[a-z_]+: ' <<<"$output")
  echo "${fig[$key.instructions_per_pixel]} instructions/pixel, stack ${fig[$key.stack_bytes]}" >&2
}
# thousands separators (no locale needed)
n() { sed -e ':a' -e 's/\([0-9]\)\([0-9]\{3\}\)\($\|,\)/\1,\2\3/' -e 'ta' <<<"$1"; }
kb() { awk -v b="$1" 'BEGIN { printf "%.1f KB", b / 1024 }'; }
# Table cells " a | b |" of run $1's figures named by the rest: ipp (instructions a pixel,
# whole), flash, ram (as it is), stack.
cells() {
  local k=$1 f v out=""
  shift
  for f; do
    case $f in
      ipp) v=$(n "${fig[$k.instructions_per_pixel]%.*}") ;;
      ram) v=${fig[$k.ram_bytes]} ;;
      *) v=$(n "${fig[$k.${f}_bytes]}") ;;
    esac
    out+=" $v |"
  done
  printf '%s' "$out"
}

symbols=
for t in "${targets[@]}"; do
  measure "$t.f32" "$t"
  if [[ $t == thumbv6m-none-eabi ]]; then
    symbols=$(llvm-nm --size-sort -S -C --radix=d \
      "${CARGO_TARGET_DIR:-examples/firmware/target}/thumbv6m-none-eabi/release/cardray-firmware" |
      tail -n 12)
  fi
  measure "$t.small" PROFILE=small "$t"
  measure "$t.f64" REAL=f64 "$t"
  for d in 1 2 3 4 5 6; do
    measure "$t.depth$d" DEPTH=$d "$t"
  done
  measure "$t.q16" REAL=q16.16 "$t"
  measure "$t.q32" REAL=q32.32 "$t"
  measure "$t.fastf32" MATH=fast "$t"
  measure "$t.fastq16" REAL=q16.16 MATH=fast "$t"
  measure "$t.lecture" SAMPLES=1 "$t" "$lecture_size" "$lecture"
  measure "$t.lectureq16" SAMPLES=1 REAL=q16.16 "$t" "$lecture_size" "$lecture"
done
m4=thumbv7em-none-eabihf
# Only the scene's primitives (qemu.sh's default) against all of them (ALL_SHAPES=1).
declare -A slim_env=([whitted]=SAMPLING=centre [cornell]=SAMPLES=1)
declare -A slim_shapes=([whitted]="spheres, a plane" [cornell]="boxes, polygons")
for t in thumbv6m-none-eabi "$m4"; do
  for s in whitted cornell; do
    measure "$t.$s.own" "${slim_env[$s]}" "$t" "$lecture_size" "$s"
    measure "$t.$s.all" "${slim_env[$s]}" ALL_SHAPES=1 "$t" "$lecture_size" "$s"
  done
done
measure "$m4.libm" FEATURES=libm-sqrt "$m4"
measure "$m4.card" VARIANT=card "$m4"
measure "$m4.card1" VARIANT=card DEPTH=1 "$m4"
measure "$m4.card2" VARIANT=card DEPTH=2 "$m4"
measure "$m4.cardsmall" VARIANT=card PROFILE=small "$m4"
measure "$m4.panic-never" FEATURES=panic-never "$m4"
# The fifth board: the Cortex-M7 (mps2-an500), double precision in hardware.
m7=(BOARD=mps2-an500 "$m4")
measure m7.f32 "${m7[@]}"
measure m7.small PROFILE=small "${m7[@]}"
measure m7.f64 REAL=f64 "${m7[@]}"
measure m7.f64small REAL=f64 PROFILE=small "${m7[@]}"
measure m7.f64libm REAL=f64 FEATURES=libm-sqrt "${m7[@]}"
measure m7.card64 REAL=f64 VARIANT=card "${m7[@]}"
# A mesh in flash: the bunny and its BVH, and the same mesh searched linearly.
bunny_size=${BUNNY_SIZE:-64}
measure "$m4.bunny" "$m4" "$bunny_size" bunny
measure "$m4.bunnynone" ACCEL=none TIMEOUT=3000 "$m4" "$bunny_size" bunny

scanline=$((3 * size))
{
  echo "<!-- generated by scripts/footprint.sh, do not edit; run it again to update -->"
  echo "# Footprint on microcontrollers"
  echo
  echo "Generated by \`scripts/footprint.sh\` on $(date -u +%Y-%m-%d) with"
  echo "$(rustc --version | cut -d' ' -f1-2) and $(qemu-system-arm --version | head -n 1 | sed 's/ (.*//')."
  echo "Every figure is from a run of \`examples/firmware/qemu.sh\`: the firmware renders the"
  echo "listing's scene (\`examples/scenes/minray.h\`, 5 spheres, \`listing\` constants) at"
  echo "${size} x ${size} (and, in its own section, the lecture renderer's \`$lecture.toml\` at"
  echo "${lecture_size} x ${lecture_size}), and every picture below equals \`cardray render\`'s byte for byte."
  echo
  echo "- **instructions/pixel**: guest instructions for the whole picture (rendering and"
  echo "  streaming it out) / pixels; QEMU runs with \`-icount shift=0\` and the firmware reads an"
  echo "  in-guest counter (SysTick on Cortex-M, \`minstret\` on RISC-V), so the count is exact"
  echo "  and the same on every run."
  echo "- **flash**: code, constants and \`.data\`'s initial values (\`llvm-size -A\`)."
  echo "- **RAM**: \`.data + .bss\`, plus the **stack**'s measured peak (painted at start-up,"
  echo "  scanned at the end). The stack holds the one row of pixels (3 x ${size} = ${scanline} bytes)"
  echo "  and, beside it rather than under the recursion, a 96-byte output buffer while a row is"
  echo "  written out. The firmware prints whole counts; \`qemu.sh\` divides."
  echo "- Profile \`release\` is \`opt-level = 3\` with LTO; \`small\` is \`opt-level = \"s\"\`."
  echo
  echo "## minray, ${size}², depth 3, f32"
  echo
  budget=$((1024 + scanline))
  # met KEY LIMIT VALUE: "met" or "missed"
  met() { if (($1 <= $2)); then echo met; else echo missed; fi; }
  echo "| target (QEMU board) | float | instructions/pixel | flash | RAM (data+bss) | stack | RAM + stack | flash, \`small\` | instructions/pixel, \`small\` | RAM + stack, \`small\` |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
  for t in "${targets[@]}"; do
    k=$t.f32 s=$t.small
    total=$((fig[$k.ram_bytes] + fig[$k.stack_bytes]))
    small_total=$((fig[$s.ram_bytes] + fig[$s.stack_bytes]))
    echo "| \`$t\` (${board[$t]}) | ${float[$t]} |$(cells "$k" ipp flash ram stack) $(n $total) |$(cells "$s" flash ipp) $(n $small_total) |"
  done
  for k in m7.f32:m7.small m4card:m4cardsmall; do
    case $k in
      m7.*) a=m7.f32 s=m7.small label="\`thumbv7em-none-eabihf\`, \`-C target-cpu=cortex-m7\` (MPS2-AN500, Cortex-M7)" fl="FPU (f32, f64)" ;;
      *) a=$m4.card s=$m4.cardsmall label="\`thumbv7em-none-eabihf\` (MPS2-AN386, Cortex-M4F), the card's constants" fl="FPU (f32)" ;;
    esac
    total=$((fig[$a.ram_bytes] + fig[$a.stack_bytes]))
    small_total=$((fig[$s.ram_bytes] + fig[$s.stack_bytes]))
    echo "| $label | $fl |$(cells "$a" ipp flash ram stack) $(n $total) |$(cells "$s" flash ipp) $(n $small_total) |"
  done
  echo
  echo "The first four rows use the listing's constants; \`thumbv6m-none-eabi\` and"
  echo "\`riscv32imac-unknown-none-elf\` are built with the firmware's \`compact\` feature (qemu.sh's"
  echo "default there: less flash for a few more instructions, docs/footprint-history.md)."
  echo
  echo "### Issue 13's targets"
  echo
  echo "minray in \`f32\` with only its primitives, speed profile (\`opt-level = 3\`): flash <= 12 KB"
  echo "(12,288 bytes) on the four boards, RAM (data + bss + stack peak) <= 1 KB plus the"
  echo "${scanline}-byte row ($(n $budget) bytes), and on the Cortex-M4F <= 1,500 instructions a"
  echo "pixel with the listing's constants and <= 1,000 with the card's."
  echo
  echo "| target | flash | target | RAM + stack | target |"
  echo "|---|---:|---|---:|---|"
  for t in "${targets[@]}"; do
    k=$t.f32
    total=$((fig[$k.ram_bytes] + fig[$k.stack_bytes]))
    echo "| \`$t\` | $(n "${fig[$k.flash_bytes]}") | $(met "${fig[$k.flash_bytes]}" 12288) | $(n $total) | $(met $total $budget) |"
  done
  echo
  listing=${fig[$m4.f32.instructions_per_pixel]} card=${fig[$m4.card.instructions_per_pixel]}
  echo "Cortex-M4F instructions a pixel: listing $(n "${listing%.*}").${listing#*.} against 1,500"
  echo "($(met "${listing%.*}" 1500)), card $(n "${card%.*}").${card#*.} against 1,000 ($(met "${card%.*}" 1000))."
  echo
  echo "### Where the instructions go (Cortex-M4F, f32)"
  echo
  echo "Measured by depth (the firmware bakes the depth in): depth 1 is the camera rays, the"
  echo "shading of their hits with its shadow rays, quantisation and the row's output; each"
  echo "further level adds one bounce of reflected and refracted rays with their shading and"
  echo "shadow rays."
  echo
  echo "| | listing | card |"
  echo "|---|---:|---:|"
  d1=${fig[$m4.depth1.instructions_per_pixel]} d2=${fig[$m4.depth2.instructions_per_pixel]}
  d3=${fig[$m4.f32.instructions_per_pixel]}
  c1=${fig[$m4.card1.instructions_per_pixel]} c2=${fig[$m4.card2.instructions_per_pixel]}
  c3=${fig[$m4.card.instructions_per_pixel]}
  diff() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", a - b }'; }
  # a figure with one decimal, thousands separated
  dec() { echo "$(n "${1%.*}").${1#*.}"; }
  echo "| primary rays (depth 1) | $(dec "$d1") | $(dec "$c1") |"
  echo "| first bounce (depth 2 - depth 1) | $(dec "$(diff "$d2" "$d1")") | $(dec "$(diff "$c2" "$c1")") |"
  echo "| second bounce (depth 3 - depth 2) | $(dec "$(diff "$d3" "$d2")") | $(dec "$(diff "$c3" "$c2")") |"
  echo "| total, depth 3 | $(dec "$d3") | $(dec "$c3") |"
  echo
  echo "With the listing's constants a ray that misses every sphere counts as a hit on a sphere"
  echo "behind it, about 10000 away (its \"sky\"); when that sphere is a diffuse one, the point"
  echo "10000 away is shaded, with shadow rays and further bounces. The card's misses cost"
  echo "nothing more. The card's primary rays alone cost $(dec "$c1") instructions a pixel"
  if ((${c1%.*} > 1000)); then
    echo "(5 sphere tests each, the camera ray's \`unit\`, the shading of the hits with their"
    echo "shadow rays, quantisation and output): more than its target of 1,000 by themselves."
  else
    echo "(5 sphere tests each, the camera ray's \`unit\`, the shading of the hits with their"
    echo "shadow rays, quantisation and output)."
  fi
  echo "Sphere tests per ray kind (counted on the host, by hand) and what each change cost:"
  echo "the history at the end of this page."
  echo
  echo "## The Cortex-M4F's square root"
  echo
  echo "| \`f32::sqrt\` on \`thumbv7em-none-eabihf\` | instructions/pixel | flash |"
  echo "|---|---:|---:|"
  echo "| \`libm::sqrtf\` (software; core feature \`libm-sqrt\`) | $(n "${fig[$m4.libm.instructions_per_pixel]%.*}") | $(n "${fig[$m4.libm.flash_bytes]}") |"
  echo "| \`VSQRT.F32\` (\`core/src/num/hw_sqrt.rs\`, the default) | $(n "${fig[$m4.f32.instructions_per_pixel]%.*}") | $(n "${fig[$m4.f32.flash_bytes]}") |"
  echo
  echo "Both are correctly rounded, so the pictures are the same bytes (checked above, and by"
  echo "\`examples/firmware/src/bin/sqrt-check.rs\` on 17 million inputs under QEMU)."
  echo
  echo "## f64 (the original program's arithmetic, soft double everywhere)"
  echo
  echo "The same scene in \`f64\` with the \`original\` hit strategy: the bytes of the original C"
  echo "program. It fits every board (their flash is 256 KB or more), though not the 12 KB"
  echo "target: double-precision software arithmetic is the difference."
  echo
  echo "| target | instructions/pixel | flash | stack |"
  echo "|---|---:|---:|---:|"
  for t in "${targets[@]}"; do
    k=$t.f64
    echo "| \`$t\` |$(cells "$k" ipp flash stack)"
  done
  echo
  echo "## The Cortex-M7 (\`BOARD=mps2-an500\`, FPv5-D16: double precision in hardware)"
  echo
  echo "\`thumbv7em-none-eabihf\` built with \`-C target-cpu=cortex-m7\` and run on QEMU's"
  echo "\`mps2-an500\`. In \`f64\` (the \`original\` hit strategy) the picture is the original C"
  echo "program's bytes: \`cardray render --real f64\`'s, which the golden tests compare with"
  echo "../shared/reference's program."
  echo
  echo "| minray, ${size}², depth 3 | instructions/pixel | flash | RAM (data+bss) | stack |"
  echo "|---|---:|---:|---:|---:|"
  echo "| \`f32\` (listing, VSQRT.F32) |$(cells m7.f32 ipp flash ram stack)"
  echo "| \`f32\`, \`small\` |$(cells m7.small ipp flash ram stack)"
  echo "| \`f64\` (listing, VSQRT.F64: core feature \`vsqrt-f64\`) |$(cells m7.f64 ipp flash ram stack)"
  echo "| \`f64\`, \`small\` |$(cells m7.f64small ipp flash ram stack)"
  echo "| \`f64\` (listing, libm's \`sqrt\`: \`FEATURES=libm-sqrt\`) |$(cells m7.f64libm ipp flash ram stack)"
  echo "| \`f64\` (card, VSQRT.F64) |$(cells m7.card64 ipp flash ram stack)"
  echo "| \`f64\` on the M4F (soft double), for comparison |$(cells "$m4.f64" ipp flash ram stack)"
  echo
  echo "## A mesh in flash: the bunny (\`examples/scenes/bunny.toml\`, ${bunny_size}², Cortex-M4F, f32)"
  echo
  echo "The Stanford bunny's 3,674 triangles (positions, normals, indices) and the BVH the host"
  echo "builds over them, baked as statics the core's \`Mesh\` and \`Accel\` borrow, on a plane,"
  echo "lit by a point light and a two-sample sphere light. Both pictures equal \`cardray render"
  echo "--real f32\`'s (with \`--accel none\` for the second)."
  echo
  echo "| mesh structure | instructions/pixel | flash | RAM (data+bss) | stack |"
  echo "|---|---:|---:|---:|---:|"
  echo "| BVH (${fig[$m4.bunny.mesh_structures]#mesh 0: bvh, }) |$(cells "$m4.bunny" ipp flash ram stack)"
  echo "| none (\`ACCEL=none\`: every ray tests every triangle) |$(cells "$m4.bunnynone" ipp flash ram stack)"
  echo
  echo "## Number formats and maths (minray, ${size}², depth 3)"
  echo
  echo "The same scene baked in each format the host renders (\`REAL=q16.16|q32.32\`, \`MATH=fast\`:"
  echo "\`cardray::Fast<T>\`, micromath's first guess and three Newton steps); each picture equals"
  echo "\`cardray render --real ... --math ...\`'s. Cells: instructions/pixel, then flash and stack in bytes."
  echo
  echo "| target | \`f32\` | \`f32\`, fast | Q16.16 | Q16.16, fast | Q32.32 | \`f64\` |"
  echo "|---|---:|---:|---:|---:|---:|---:|"
  for t in "${targets[@]}"; do
    row="| \`$t\`"
    for k in f32 fastf32 q16 fastq16 q32 f64; do
      row+=" | $(n "${fig[$t.$k.instructions_per_pixel]%.*}")<br>$(n "${fig[$t.$k.flash_bytes]}") / $(n "${fig[$t.$k.stack_bytes]}")"
    done
    echo "$row |"
  done
  echo
  m0=thumbv6m-none-eabi
  echo "On the Cortex-M0, Q16.16 costs $(n "${fig[$m0.q16.instructions_per_pixel]%.*}") instructions a pixel against"
  echo "$(n "${fig[$m0.f32.instructions_per_pixel]%.*}") for soft-float \`f32\`, and fast maths takes it to"
  echo "$(n "${fig[$m0.fastq16.instructions_per_pixel]%.*}"). Q32.32 costs $(n "${fig[$m0.q32.instructions_per_pixel]%.*}") and soft \`f64\`"
  echo "$(n "${fig[$m0.f64.instructions_per_pixel]%.*}"): Q32.32's 64 x 64-bit products and 128-bit quotients are software"
  echo "routines on a 32-bit core. Which format is accurate enough for a scene: docs/charts.md."
  echo
  echo "## The lecture renderer (\`examples/scenes/$lecture.toml\`, ${lecture_size}², depth 5, one ray a pixel)"
  echo
  echo "\`whitted::Renderer\` over the baked \`World\` (8 objects, one of each primitive, three"
  echo "with transforms; a point and a directional light; \`SAMPLES=1\`: regular sampling, one ray"
  echo "through each pixel's centre). The scene uses every primitive, so the firmware carries"
  echo "them all, and the look-at camera's \`f64\` \`tan\`: flash is larger than minray's."
  echo
  echo "| target | instructions/pixel | flash | RAM (data+bss) | stack | Q16.16: instructions/pixel | flash | stack |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|"
  for t in "${targets[@]}"; do
    k=$t.lecture q=$t.lectureq16
    echo "| \`$t\` |$(cells "$k" ipp flash ram stack)$(cells "$q" ipp flash stack)"
  done
  echo
  echo "## Only the scene's primitives (f32, ${lecture_size}²)"
  echo
  echo "\`qemu.sh\` builds the firmware with \`--no-default-features\` and only the core's \`shape-*\`"
  echo "features the scene uses (\`cardray analyze --features-only SCENE\`); \`ALL_SHAPES=1\` builds"
  echo "every primitive in, as a plain \`cargo build\` does. Same pictures either way."
  echo
  echo "| target | scene (primitives) | flash, every primitive | flash, the scene's | saved | instructions/pixel, every / the scene's |"
  echo "|---|---|---:|---:|---:|---:|"
  for t in thumbv6m-none-eabi "$m4"; do
    for s in whitted cornell; do
      a=$t.$s.all o=$t.$s.own
      echo "| \`$t\` | \`$s.toml\` (${slim_shapes[$s]}) | $(n "${fig[$a.flash_bytes]}") | $(n "${fig[$o.flash_bytes]}") | $(n $((fig[$a.flash_bytes] - fig[$o.flash_bytes]))) | $(n "${fig[$a.instructions_per_pixel]%.*}") / $(n "${fig[$o.instructions_per_pixel]%.*}") |"
    done
  done
  echo
  echo "## Peak stack against recursion depth (f32, ${size}², bytes)"
  echo
  echo "Each level of depth adds one frame of minray's \`trace\`; the rest is the start-up code,"
  echo "the render loop, the row (${scanline} bytes) and the semihosting calls."
  echo
  echo "| target | depth 1 | 2 | 3 | 4 | 5 | 6 | per level |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|"
  for t in "${targets[@]}"; do
    row="| \`$t\`"
    for d in 1 2 3 4 5 6; do row+=" | $(n "${fig[$t.depth$d.stack_bytes]}")"; done
    per=$(( (fig[$t.depth6.stack_bytes] - fig[$t.depth1.stack_bytes]) / 5 ))
    echo "$row | $per |"
  done
  echo
  echo "## No reachable panic"
  echo
  echo "With the firmware's \`panic-never\` feature the panic handler calls a function that"
  echo "exists nowhere, so the image links only if no panic is reachable. The release build"
  echo "for \`$m4\` links and renders the same picture: flash $(n "${fig[$m4.panic-never.flash_bytes]}"),"
  echo "$(n "${fig[$m4.panic-never.instructions_per_pixel]%.*}") instructions/pixel."
  echo
  echo "## Largest symbols, \`thumbv6m-none-eabi\`, release"
  echo
  echo "| bytes | symbol |"
  echo "|---:|---|"
  sort -k2 -nr <<<"$symbols" | awk '{ size = $2 + 0; $1 = ""; $2 = ""; $3 = ""; sub(/^ +/, ""); sub(/::h[0-9a-f]+$/, ""); gsub(/\$LT\$/, "<"); gsub(/\$GT\$/, ">"); gsub(/\|/, "\\|"); printf "| %d | `%s` |\n", size, $0 }'
  echo
  cat docs/footprint-history.md
} >"$out.tmp"
mv "$out.tmp" "$out"
echo "footprint.sh: wrote $out" >&2
