#!/usr/bin/env bash
# Draws SCENE on the LM3S6965 board's OLED under QEMU (`lm3s6965evb`: an SSD0323 controller,
# 128 x 64 pixels, 16 grey levels, on SSI0), captures the display with the QEMU monitor's
# `screendump`, and checks the capture against the host's render of the same scene reduced
# to the same grey levels. Prints the firmware's figures as `key: value` lines.
#
#   examples/firmware/oled.sh [SCENE] [PNG]
#
# SCENE  a name in examples/scenes or a path (default minray), rendered at 128 x 64 in f32
# PNG    also write the capture there as a PNG (512 x 256, as QEMU shows the panel: each
#        pixel 4 x 4), e.g. docs/images/oled.png
#
# Environment: TIMEOUT (seconds for the QEMU run, default 120), QUIET=1 (no build output).
# Exit status: 0 when every pixel of the capture has the host's grey level, 1 when one
# differs or a step fails, 2 for bad arguments. Needs qemu-system-arm and python3.
set -euo pipefail

usage() {
  sed -n '2,/^set -euo/p' "$0" | sed -e '/^set -euo/d' -e 's/^# \{0,1\}//' >&2
  exit 2
}
[[ $# -le 2 ]] || usage
scene=${1:-minray} png=${2:-}
timeout_s=${TIMEOUT:-120}
target=thumbv7m-none-eabi

here=$(cd "$(dirname "$0")" && pwd)
[[ -n ${CARGO_TARGET_DIR:-} ]] && export CARGO_TARGET_DIR=$(realpath -m "$CARGO_TARGET_DIR")
root=$(cd "$here/../.." && pwd)
[[ -z $png ]] || png=$(realpath -m "$png")

if [[ -f $scene ]]; then
  scene_path=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
elif [[ -f $root/examples/scenes/$scene.h ]]; then
  scene_path=$root/examples/scenes/$scene.h
elif [[ -f $root/examples/scenes/$scene.toml ]]; then
  scene_path=$root/examples/scenes/$scene.toml
else
  echo "oled.sh: no scene $scene (looked for it as a path and in examples/scenes/)" >&2
  exit 2
fi
name=$(basename "${scene_path%.*}")

out_dir=$root/target/firmware/$target-oled
mkdir -p "$out_dir"
# One firmware build at a time (qemu.sh takes the same lock: the build directory is shared).
exec 9>"$root/target/firmware/.qemu.sh.lock"
flock 9
log=$out_dir/$name.log
capture=$out_dir/$name.screen.ppm
host_ppm=$out_dir/$name.host.ppm
socket=$out_dir/monitor.sock
rm -f "$capture" "$socket" "$log"

quiet=()
[[ -n ${QUIET:-} ]] && quiet=(--quiet)
shapes=$(cd "$root" && cargo run --quiet -p cardray-host -- analyze --features-only "$scene_path")
[[ ,$shapes, == *,shape-mesh,* ]] && shapes+=,accel-bvh
export CARDRAY_SCENE=$scene_path CARDRAY_SIZE=128 CARDRAY_HEIGHT=64
export CARDRAY_REAL=f32 CARDRAY_MATH=exact CARDRAY_BOARD=
export CARDRAY_DEPTH= CARDRAY_VARIANT= CARDRAY_ACCEL= CARDRAY_SAMPLING= CARDRAY_SAMPLES= CARDRAY_SEED=
(cd "$here" && cargo build "${quiet[@]}" --release --target "$target" --no-default-features \
  --features "oled${shapes:+,$shapes}")
elf=${CARGO_TARGET_DIR:-$here/target}/$target/release/cardray-firmware

# The firmware draws, reports `oled: drawn` and waits; then the monitor takes the picture and
# quits QEMU. The same command line as .cargo/config.toml's runner, with a monitor socket.
qemu-system-arm -machine lm3s6965evb -display none -serial null -icount shift=0 \
  -monitor "unix:$socket,server=on,wait=off" \
  -semihosting-config enable=on,target=native -kernel "$elf" >/dev/null 2>"$log" &
qemu=$!
trap 'kill "$qemu" 2>/dev/null || true' EXIT
set +e
python3 - "$socket" "$log" "$capture" "$timeout_s" "$qemu" <<'EOF'
import os, socket, sys, time

path, log, capture, timeout, pid = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), int(sys.argv[5])
deadline = time.monotonic() + timeout

def alive():
    try:
        os.kill(pid, 0)
        return True
    except OSError:
        return False

def fail(message):
    sys.exit(f"oled.sh: {message}")

def drawn():
    try:
        return b"oled: drawn\n" in open(log, "rb").read()
    except FileNotFoundError:
        return False

while not drawn():
    if not alive():
        fail("QEMU exited before the picture was drawn")
    if time.monotonic() > deadline:
        fail(f"the picture was not drawn within {timeout:g}s")
    time.sleep(0.05)
monitor = socket.socket(socket.AF_UNIX)
monitor.settimeout(max(1.0, deadline - time.monotonic()))
monitor.connect(path)

def until_prompt():
    seen = b""
    while not seen.endswith(b"(qemu) "):
        part = monitor.recv(4096)
        if not part:
            fail("the QEMU monitor closed")
        seen += part
    return seen

until_prompt()
monitor.sendall(f"screendump {capture}\n".encode())
until_prompt()
monitor.sendall(b"quit\n")
# QEMU closes the monitor when it quits.
while monitor.recv(4096):
    pass
monitor.close()
EOF
status=$?
set -e
# QEMU has quit (or is stopped here: the firmware waits for ever after drawing).
for _ in {1..50}; do kill -0 "$qemu" 2>/dev/null || break; sleep 0.1; done
kill "$qemu" 2>/dev/null || true
wait "$qemu" 2>/dev/null || true
trap - EXIT
if [[ $status -ne 0 || ! -s $capture ]]; then
  cat "$log" >&2
  echo "oled.sh: no capture of the display" >&2
  exit 1
fi
grep -E "^[a-z_]+: " "$log"
echo "capture: ${capture#"$root"/}"

(cd "$root" && cargo run "${quiet[@]}" -p cardray-host -- render "$scene_path" -o "$host_ppm" \
  --real f32 --math exact --width 128 --height 64 --quiet)
# The check: each panel pixel is a uniform 4 x 4 block of grey level * 17 in the capture, and
# the level is the host pixel's, reduced as src/oled.rs's Grey4 reduces it.
python3 - "$capture" "$host_ppm" "$png" <<'EOF'
import struct, sys, zlib

def ppm(path):
    data = open(path, "rb").read()
    fields, at = [], 0
    while len(fields) < 4:
        while data[at:at + 1].isspace():
            at += 1
        if data[at:at + 1] == b"#":
            at = data.index(b"\n", at)
            continue
        end = at
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[at:end])
        at = end
    if fields[0] != b"P6" or fields[3] != b"255":
        sys.exit(f"oled.sh: {path}: not an 8-bit binary PPM")
    width, height = int(fields[1]), int(fields[2])
    return width, height, data[at + 1:at + 1 + 3 * width * height]

capture, host, png = sys.argv[1], sys.argv[2], sys.argv[3]
sw, sh, screen = ppm(capture)
hw, hh, render = ppm(host)
if (sw, sh) != (4 * 128, 4 * 64) or (hw, hh) != (128, 64):
    sys.exit(f"oled.sh: sizes {sw}x{sh} (capture) and {hw}x{hh} (host), not 512x256 and 128x64")
wrong = []
for y in range(64):
    for x in range(128):
        r, g, b = render[3 * (128 * y + x):3 * (128 * y + x) + 3]
        luma = (77 * r + 150 * g + 29 * b + 128) >> 8
        want = (2 * 15 * luma + 255) // 510 * 17
        block = {screen[3 * (sw * (4 * y + j) + 4 * x + i) + c]
                 for j in range(4) for i in range(4) for c in range(3)}
        if block != {want}:
            wrong.append((x, y, sorted(block), want))
print(f"oled_pixels_matching: {128 * 64 - len(wrong)} of {128 * 64}")
if png:
    # Grey, 8 bits: the capture's red channel (the capture is grey).
    rows = b"".join(b"\0" + screen[3 * sw * y:3 * sw * (y + 1):3] for y in range(sh))
    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    with open(png, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", sw, sh, 8, 0, 0, 0, 0))
                  + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))
    print(f"png: {png}")
if wrong:
    for x, y, got, want in wrong[:5]:
        print(f"oled.sh: pixel ({x}, {y}) shows {got}, the host's level gives {want}", file=sys.stderr)
    print("matches_host: no")
    sys.exit(1)
print("matches_host: yes")
EOF
