"""The playground in headless Chromium, checked against the `cardray` command.

Run by test.sh (which installs Chromium, its driver and selenium, and starts the server).
Each check prints one line; the first failure raises and the script exits non-zero.
"""

import argparse
import base64
import pathlib
import subprocess
import sys
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

# A render of the lecture's scene takes about a second in the page; a slow, shared machine
# gets far longer.
TIMEOUT_S = 120

# The glass sphere's first line in examples/scenes/minray.h, and the same sphere moved
# (an edit a teacher would make) or given a negative radius (a bad scene).
GLASS = "  0., 6., .5,    1., 1., 1.,   .9,"
MOVED = "  0.4, 6., .8,   1., 1., 1.,   .9,"
NEGATIVE = "  0., 6., .5,    1., 1., 1.,   -1,"

FORMATS = ["f64", "f32", "q32.32", "q16.16"]


class Failure(Exception):
    pass


def check(condition, what):
    if not condition:
        raise Failure(what)
    print(f"web test: ok: {what}")


class Cli:
    """The command, run on the page's text saved under the page's file name, so its
    messages name the same file."""

    def __init__(self, cardray, work):
        self.cardray = str(pathlib.Path(cardray).resolve())
        self.folder = pathlib.Path(work) / "scene"
        self.folder.mkdir(parents=True, exist_ok=True)

    def run(self, name, text, *args):
        (self.folder / name).write_text(text)
        return subprocess.run(
            [self.cardray, *args],
            cwd=self.folder,
            capture_output=True,
            text=False,
            check=False,
        )

    def render(self, name, text, real):
        out = self.folder / "picture.ppm"
        result = self.run(name, text, "render", name, "--real", real, "-o", out.name, "--quiet")
        if result.returncode != 0:
            raise Failure(f"cardray render failed: {result.stderr.decode()}")
        return ppm_pixels(out.read_bytes())

    def message(self, name, text):
        out = self.folder / "refused.ppm"
        result = self.run(name, text, "render", name, "-o", out.name, "--quiet")
        check(result.returncode != 0, "the command refuses the bad scene")
        check(not out.exists(), "and writes no picture")
        return result.stderr.decode().rstrip("\n")

    def explain(self, name, text, x, y, real):
        result = self.run(name, text, "explain", name, str(x), str(y), "--real", real)
        if result.returncode != 0:
            raise Failure(f"cardray explain failed: {result.stderr.decode()}")
        return result.stdout.decode()


def ppm_pixels(data):
    """A binary PPM's width, height and RGB bytes."""
    fields = []
    i = 0
    while len(fields) < 4:
        while data[i : i + 1].isspace():
            i += 1
        j = i
        while not data[j : j + 1].isspace():
            j += 1
        fields.append(data[i:j])
        i = j
    assert fields[0] == b"P6" and fields[3] == b"255", fields
    return int(fields[1]), int(fields[2]), data[i + 1 :]


class Page:
    def __init__(self, driver):
        self.driver = driver

    def js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def state(self):
        return self.js("return [document.body.dataset.state, Number(document.body.dataset.renders)]")

    def wait(self, after, what):
        """Waits until a render or refusal later than `after` finishes; its state."""
        deadline = time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            state, renders = self.state()
            if renders > after and state in ("rendered", "error"):
                return state
            time.sleep(0.1)
        raise Failure(f"{what}: no render within {TIMEOUT_S} s (state {self.state()})")

    def renders(self):
        return self.state()[1]

    def pixels(self):
        """The canvas: width, height and RGB bytes (alpha dropped)."""
        width, height, data = self.js(
            """
            const c = document.getElementById('canvas');
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            const rgb = new Uint8Array(c.width * c.height * 3);
            for (let i = 0, j = 0; i < d.length; i += 4, j += 3) {
              rgb[j] = d[i]; rgb[j + 1] = d[i + 1]; rgb[j + 2] = d[i + 2];
            }
            let s = '';
            for (let i = 0; i < rgb.length; i += 0x8000) {
              s += String.fromCharCode.apply(null, rgb.subarray(i, i + 0x8000));
            }
            return [c.width, c.height, btoa(s)];
            """
        )
        return width, height, base64.b64decode(data)

    def text(self):
        return self.js("return document.getElementById('editor').value")

    def file_name(self):
        return self.js("return document.getElementById('file').textContent")

    def type_text(self, text):
        """Puts `text` in the editor, the last character typed as a key press."""
        editor = self.driver.find_element(By.ID, "editor")
        self.js(
            "const e = document.getElementById('editor'); e.value = arguments[0];"
            "e.focus(); e.setSelectionRange(e.value.length, e.value.length);",
            text[:-1],
        )
        editor.send_keys(text[-1])

    def select(self, control, value):
        Select(self.driver.find_element(By.ID, control)).select_by_value(value)


def main():
    parser = argparse.ArgumentParser()
    for name in ("url", "cardray", "chrome", "driver", "work", "screenshot"):
        parser.add_argument(f"--{name}", required=True)
    args = parser.parse_args()
    cli = Cli(args.cardray, args.work)

    options = webdriver.ChromeOptions()
    options.binary_location = args.chrome
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-dev-shm-usage",
        "--window-size=1240,1180",
        "--force-device-scale-factor=1",
    ):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(executable_path=args.driver), options=options)
    try:
        run(driver, cli, args)
    finally:
        driver.quit()


def run(driver, cli, args):
    page = Page(driver)
    driver.get(args.url)
    state = page.wait(0, "the first render")
    check(state == "rendered", f"the page renders the lecture's scene (state {state})")
    name = page.file_name()
    text = page.text()
    check(name == "minray.h" and GLASS in text, "the editor holds examples/scenes/minray.h")

    first = page.pixels()
    check(first == cli.render(name, text, "f64"), "the f64 picture is cardray render --real f64's, byte for byte")

    # Every number format, each against the command's render in it; then the difference
    # view's count against the two pictures.
    exact = first[2]
    for index, real in enumerate(FORMATS[1:], start=1):
        before = page.renders()
        page.select("format", str(index))
        page.wait(before, real)
        check(page.pixels() == cli.render(name, text, real), f"the {real} picture is cardray render --real {real}'s")
    before = page.renders()
    page.select("format", "1")
    page.wait(before, "f32")
    before = page.renders()
    page.select("view", "difference")
    page.wait(before, "the difference view")
    f32 = cli.render(name, text, "f32")[2]
    off = sum(1 for i in range(0, len(exact), 3) if exact[i : i + 3] != f32[i : i + 3])
    shown = int(page.js("return document.body.dataset.pixelsOff"))
    check(shown == off, f"the difference view counts the {off} pixels where f32 differs from f64")
    before = page.renders()
    page.select("view", "picture")
    page.wait(before, "the picture view")
    before = page.renders()
    page.select("format", "0")
    page.wait(before, "f64 again")

    # A teacher moves the glass sphere: the picture changes, to the command's picture of
    # the edited text.
    moved = text.replace(GLASS, MOVED)
    before = page.renders()
    page.type_text(moved)
    state = page.wait(before, "the edited scene")
    edited = page.pixels()
    check(state == "rendered" and edited != first, "moving the glass sphere changes the picture")
    check(edited == cli.render(name, moved, "f64"), "the edited picture is the command's render of the edited text")

    # A bad scene: the command's message, word for word.
    bad = text.replace(GLASS, NEGATIVE)
    before = page.renders()
    page.type_text(bad)
    state = page.wait(before, "the bad scene")
    shown = driver.find_element(By.ID, "error").text
    expected = cli.message(name, bad)
    check(state == "error", "the page refuses the bad scene")
    check(shown == expected, f"the page shows the command's message: {expected!r}")

    before = page.renders()
    page.type_text(text)
    check(page.wait(before, "the scene restored") == "rendered", "the restored scene renders again")
    check(page.pixels() == first, "the restored scene's picture is the first one")

    # A click on a pixel of the glass sphere: its ray tree, as `cardray explain` prints it.
    canvas = driver.find_element(By.ID, "canvas")
    for format_index, real in ((1, "f32"), (0, "f64")):
        before = page.renders()
        page.select("format", str(format_index))
        page.wait(before, real)
        trees = int(page.js("return Number(document.body.dataset.trees || 0)"))
        # Selenium's offsets are from the element's centre; the canvas shows one pixel a
        # CSS pixel, and the page says which pixel it took.
        ActionChains(driver).move_to_element_with_offset(canvas, 10, -60).click().perform()
        deadline = time.monotonic() + TIMEOUT_S
        while int(page.js("return Number(document.body.dataset.trees || 0)")) <= trees:
            if time.monotonic() > deadline:
                raise Failure("no ray tree after a click")
            time.sleep(0.1)
        x, y = page.js("const p = document.getElementById('pixel').dataset; return [Number(p.x), Number(p.y)]")
        shown = page.js("return document.getElementById('tree').textContent")
        expected = cli.explain(name, text, x, y, real)
        check(shown.rstrip("\n") == expected.rstrip("\n"), f"pixel ({x}, {y})'s tree in {real} is cardray explain's")
        last = expected.rstrip("\n").splitlines()[-1]
        check(last.startswith(f"pixel ({x}, {y}) = "), f"and ends with the pixel: {last!r}")

    screenshot = pathlib.Path(args.screenshot)
    screenshot.parent.mkdir(parents=True, exist_ok=True)
    driver.save_screenshot(str(screenshot))
    print(f"web test: screenshot {screenshot}")


if __name__ == "__main__":
    try:
        main()
    except Failure as failure:
        print(f"web test: FAILED: {failure}", file=sys.stderr)
        sys.exit(1)
