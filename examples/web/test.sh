#!/usr/bin/env bash
# The playground in a real browser: installs what a fresh machine lacks (Debian's chromium
# and chromium-driver when root, selenium from PyPI in a venv), starts `cardray playground`
# on a free port and drives headless Chromium through test.py: the page's pictures against
# `cardray render`, an edited sphere, a bad scene's message, a pixel's ray tree against
# `cardray explain`, and a screenshot. Stops the server it started; exits non-zero on any
# failure.
#
#   examples/web/test.sh                  # the screenshot goes to target/web-test/
#   SCREENSHOT=docs/images/playground.png examples/web/test.sh
set -euo pipefail
cd "$(dirname "$0")/../.."

say() { printf 'web test: %s\n' "$*"; }
target=${CARGO_TARGET_DIR:-target}
work=$target/web-test
mkdir -p "$work"

# Chromium and the WebDriver of the same build (Selenium is told where it is, so Selenium
# Manager never downloads a driver or a browser).
chrome=$(command -v chromium || true)
driver=/usr/bin/chromedriver
if [[ -z $chrome || ! -x $driver ]]; then
  if [[ $(id -u) -eq 0 ]]; then
    say "installing chromium and chromium-driver"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      chromium chromium-driver
    chrome=$(command -v chromium)
  else
    say "needs chromium and chromium-driver: apt-get install chromium chromium-driver (as root)" >&2
    exit 1
  fi
fi
"$chrome" --version

# Selenium in a venv of its own.
venv=$work/venv
if ! "$venv/bin/python" -c 'import selenium' 2>/dev/null; then
  if ! python3 -m venv --help >/dev/null 2>&1 && [[ $(id -u) -eq 0 ]]; then
    apt-get update && apt-get install -y --no-install-recommends python3-venv
  fi
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check 'selenium==4.*'
fi
"$venv/bin/python" -c 'import selenium; print("selenium", selenium.__version__)'

# The command (the server and the oracle); the server builds the page's module itself.
cargo build --release
cardray=$target/release/cardray

log=$work/server.log
"$cardray" playground --port 0 >"$log" 2>&1 &
server=$!
stop() {
  kill "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
}
trap stop EXIT

url=
for _ in $(seq 1 1200); do
  url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$log" | head -n 1 || true)
  [[ -n $url ]] && break
  if ! kill -0 "$server" 2>/dev/null; then
    cat "$log" >&2
    say "the playground did not start" >&2
    exit 1
  fi
  sleep 0.5
done
if [[ -z $url ]]; then
  cat "$log" >&2
  say "no address from the playground within 10 minutes" >&2
  exit 1
fi
say "playground at $url"

SE_OFFLINE=true "$venv/bin/python" examples/web/test.py \
  --url "$url" --cardray "$cardray" --chrome "$chrome" --driver "$driver" \
  --work "$work" --screenshot "${SCREENSHOT:-$work/playground.png}"
