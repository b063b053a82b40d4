#!/usr/bin/env python3
"""The analysis behind scripts/firmware-profile.sh: reads QEMU's execution log of a firmware
image run with one instruction a translation block, and writes a Markdown report.

  instructions: every `Trace` line is one executed instruction; counted by address, then
                by the image's functions, the source's (DWARF inline frames), call paths,
                source lines and single instructions, per pixel of the picture.
  stack:        `-d cpu` adds the registers before each instruction; the calls are followed
                (a call instruction, then a return to its next address with the stack
                pointer back) and the chain of frames at the lowest stack pointer is given,
                frame by frame.

Only the standard library and LLVM's tools (llvm-nm, llvm-objdump, llvm-addr2line).
"""

import argparse
import bisect
import collections
import json
import re
import subprocess
import sys

LEGACY = {
    "$LT$": "<", "$GT$": ">", "$C$": ",", "$u20$": " ", "$RF$": "&", "$BP$": "*",
    "$u7b$": "{", "$u7d$": "}", "$u27$": "'", "$u5b$": "[", "$u5d$": "]", "$SP$": "@",
    "$u7e$": "~", "$u3b$": ";", "$u2b$": "+", "$u22$": '"',
}


def clean(name):
    """A Rust symbol as a reader writes it: no hash, no legacy-mangling escapes."""
    name = re.sub(r"::h[0-9a-f]{16}$", "", name)
    for code, text in LEGACY.items():
        name = name.replace(code, text)
    return name.replace("..", "::")


def strip_generics(name):
    depth, out = 0, []
    for ch in name:
        if ch == "<":
            depth += 1
        elif ch == ">":
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return "".join(out)


def short(name):
    """A function's name without its crate path and generic parameters: `Type::method`
    (`<Vec3<R> as Sub>::sub` is `Vec3::sub`), closures as `Type::method::{{closure}}`."""
    name = re.sub(r"(^|::)_(?=[<{])", r"\1", clean(name))
    m = re.match(r"^<(.+?) as .+?>::(.+)$", name)
    if m:
        kind = strip_generics(m.group(1)).split("::")[-1]
        name = kind + "::" + strip_generics(m.group(2))
    parts = [p for p in strip_generics(name).split("::") if p]
    if not parts:
        return name
    closures = 0
    while len(parts) > closures + 1 and parts[-1 - closures].startswith("{{"):
        closures += 1
    return "::".join(parts[-(2 + closures):])


class Image:
    """The image's functions, instructions and debug information."""

    def __init__(self, elf, root):
        self.elf, self.root = elf, root.rstrip("/") + "/"
        self.symbols = []  # (start, end, name) of code symbols, by start
        self.values = {}  # every symbol's value by name (the linker's `_stack_start`, ...)
        out = subprocess.run(["llvm-nm", "-n", "-S", "-C", "--defined-only", elf],
                             capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if len(parts) >= 3:
                self.values.setdefault(parts[-1], int(parts[0], 16))
            if len(parts) >= 4 and parts[2] in "tTwW" and not parts[3].startswith((".L", "$")):
                start, size = int(parts[0], 16), int(parts[1], 16)
                self.symbols.append((start, start + size, " ".join(parts[3:])))
        self.symbols.sort()
        self.starts = [s[0] for s in self.symbols]
        self.text = {}  # address -> disassembly
        out = subprocess.run(["llvm-objdump", "-d", "--no-show-raw-insn", elf],
                             capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            m = re.match(r"^\s*([0-9a-f]+):\s+(\S.*)$", line)
            if m:
                self.text[int(m.group(1), 16)] = " ".join(m.group(2).split())
        self.addresses = sorted(self.text)

    def symbol(self, pc):
        i = bisect.bisect_right(self.starts, pc) - 1
        if i >= 0 and self.symbols[i][0] <= pc < max(self.symbols[i][1], self.symbols[i][0] + 1):
            return self.symbols[i][2]
        # Zero-sized labels (hand-written assembly): the nearest one below.
        return self.symbols[i][2] if i >= 0 else "?"

    def far_jump(self, pc, text):
        """Whether a `bl` at `pc` is a branch inside its own function, not a call: LLVM's
        Thumb-1 code (ARMv6-M) jumps further than `b` reaches with `bl`."""
        m = re.match(r"^bl\s+(0x[0-9a-f]+)", text)
        if not m:
            return False
        to = int(m.group(1), 16)
        i = bisect.bisect_right(self.starts, pc) - 1
        return i >= 0 and self.symbols[i][0] < to < self.symbols[i][1]

    def next_address(self, pc):
        i = bisect.bisect_right(self.addresses, pc)
        return self.addresses[i] if i < len(self.addresses) else pc + 4

    def frames(self, pcs):
        """Each address's inline frames, innermost first: (function, file:line, whether the
        source is this repository's)."""
        pcs = sorted(pcs)
        out = subprocess.run(["llvm-addr2line", "--output-style=JSON", "-f", "-i", "-C",
                              "-e", self.elf], input="".join(f"0x{pc:x}\n" for pc in pcs),
                             capture_output=True, text=True, check=True).stdout
        result = {}
        for pc, line in zip(pcs, out.splitlines()):
            frames = []
            for f in json.loads(line).get("Symbol", []):
                where = f.get("FileName", "") or "?"
                ours = where.startswith(self.root)
                if ours:
                    where = where[len(self.root):]
                elif "/library/" in where:  # the standard library's sources
                    where = where[where.index("/library/") + 1:]
                elif "/.cargo/registry/" in where:
                    where = re.sub(r"^.*/\.cargo/registry/src/[^/]+/", "", where)
                function = f.get("FunctionName", "?")
                if function.startswith(".L") or function in ("", "??"):
                    # (RISC-V's debug information names some functions by a local label.)
                    function = self.symbol(pc)
                frames.append((short(function),
                               f"{where}:{f.get('Line', 0)}", ours))
            result[pc] = frames or [(short(self.symbol(pc)), "?", True)]
        return result


def figures(path):
    values = {}
    with open(path) as f:
        for line in f:
            key, sep, value = line.partition(": ")
            if sep:
                values[key.strip()] = value.strip()
    return values


def trace_lines(path):
    with open(path, "rb") as f:
        yield from f


def pc_of(line):
    # Trace 0: 0x7f... [cs_base/PC/flags/cflags] symbol
    start = line.index(b"[") + 1
    first = line.index(b"/", start)
    return int(line[first + 1:line.index(b"/", first + 1)], 16)


def table(rows, header, align):
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join("---:" if a == "r" else "---" for a in align) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def per_pixel(n, pixels):
    return f"{n / pixels:,.1f}"


def code(text):
    return "`" + text.replace("`", "'").replace("|", "\\|") + "`"


def describe(fig):
    board = fig.get("board") or "default board"
    return (f"`{fig.get('target')}` ({board}), {fig.get('scene')}, {fig.get('real')}, "
            f"{fig.get('width')} x {fig.get('height')}, depth {fig.get('depth', '?')}, "
            f"{fig.get('variant', fig.get('renderer', ''))}, profile {fig.get('profile')}")


def ours(frames):
    """The frames from this repository's sources, outermost first, a closure folded into
    the function it is written in and a function that calls itself inline given once."""
    names = []
    for name, _where, mine in reversed(frames):
        if not mine:
            continue
        name = re.sub(r"(::\{\{closure\}\})+$", "", name)
        if not names or names[-1] != name:
            names.append(name)
    return names


def instructions(args):
    image = Image(args.elf, args.root)
    fig = figures(args.figures)
    pixels = int(fig["pixels"])
    # The firmware counts between its two readings of the instruction clock: calls of the
    # Cortex-M firmware's `Clock::instructions` (never inlined, so the debug information's
    # line tables, which LTO can lose, are not needed) or, on RISC-V, the reads of
    # `minstret`. The window is from the first execution of a reading to the last one.
    everywhere = image.frames(image.addresses)
    clock = [s for s in image.symbols if s[2].split("::")[-2:-1] == ["instructions"]
             and "Clock" in s[2]]
    markers = ({pc for pc in image.addresses if clock[0][0] <= pc < clock[0][1]} if clock
               else {pc for pc, text in image.text.items() if "instret" in text})
    # Code without debug information of this repository (compiler-builtins' soft-float and
    # integer routines, memclr) counts for the call site in this repository's code that
    # called it: the calls are followed (a call instruction, then its return address).
    calls = {pc: image.next_address(pc) for pc, text in image.text.items()
             if is_call(text) and not image.far_jump(pc, text)}
    foreign = {pc for pc, chain in everywhere.items() if not any(f[2] for f in chain)}
    counts, after_last, before = (collections.Counter() for _ in range(3))
    # The calls being made: their return addresses, and the call instructions' addresses
    # (outermost first; a tuple, so it is a key as it is).
    started, whole, returns, sites, pending = False, 0, [], (), None
    live = collections.Counter()  # how many times each return address is on `returns`
    for line in trace_lines(args.trace):
        if not line.startswith(b"Trace"):
            continue
        pc = pc_of(line)
        whole += 1
        if pending is not None:
            returns.append(calls[pending])
            live[calls[pending]] += 1
            sites += (pending,)
            pending = None
        if returns and pc == returns[-1]:
            # One return ends one call, even where the caller's own call from the same
            # place is next on the stack (minray's `trace` calling itself).
            live[returns.pop()] -= 1
            sites = sites[:-1]
        elif live[pc] > 0:
            # A return to a caller further out: the calls above it ended without passing
            # their own return addresses (a soft-float routine's early exits on ARMv6-M).
            while returns[-1] != pc:
                live[returns.pop()] -= 1
                sites = sites[:-1]
            live[returns.pop()] -= 1
            sites = sites[:-1]
        if pc in calls:
            pending = pc
        if pc in markers:
            started = True
            # Everything since the last marker belongs to the window after all.
            counts.update(after_last)
            after_last.clear()
        (after_last if started else before)[(pc, sites)] += 1
    windowed = started
    if not windowed:
        counts.update(before)
        counts.update(after_last)
    if not windowed or not counts:
        sys.exit("firmware_profile.py: the trace shows no two readings of the firmware's clock")
    total = sum(counts.values())
    firmware = int(fig["instructions"])
    frames = everywhere
    # The two counts differ only by the clock's reading at either end of the window.
    if abs(total - firmware) > max(1000, firmware // 2000):
        sys.exit(f"firmware_profile.py: the trace counted {total:,} instructions where the "
                 f"firmware counted {firmware:,}: the trace is not the firmware's run")

    def own_frames(pc):
        chain = frames.get(pc) or [(short(image.symbol(pc)), "?", False)]
        if pc in foreign:
            # A routine without this repository's debug information (compiler-builtins):
            # its symbol's name.
            return [short(image.symbol(pc))]
        return ours(chain)

    site_frames = {}
    paths = {}
    for key in counts:
        pc, stack = key
        if stack not in site_frames:
            names = []
            for site in stack:
                names += [] if site in foreign else ours(frames.get(site) or [])
            site_frames[stack] = names
        names = site_frames[stack] + own_frames(pc)
        paths[key] = [n for i, n in enumerate(names) if i == 0 or names[i - 1] != n]
    # A function found more than once on a path calls itself (minray's `trace`, through
    # `shade`): how many times it is on the path is the level of recursion.
    recursive = collections.Counter()
    for path in paths.values():
        for name, k in collections.Counter(path).items():
            if k > 1:
                recursive[name] = max(recursive[name], k)
    level_of = max(recursive, key=lambda n: (recursive[n], n)) if recursive else None

    by_symbol, self_count, inclusive, by_line, by_path, by_level = (
        collections.Counter() for _ in range(6))
    by_pc = collections.Counter()
    for key, n in counts.items():
        pc, stack = key
        by_pc[pc] += n
        by_symbol[short(image.symbol(pc))] += n
        path = paths[key]
        chain = frames.get(pc) or [(short(image.symbol(pc)), "?", False)]
        if pc in foreign:
            caller = next((c for c in reversed(stack) if c not in foreign), None)
            where = next((f[1] for f in frames.get(caller, []) if f[2]), "?")
            inner = (short(image.symbol(pc)), where)
        else:
            inner = next((f for f in chain if f[2]), chain[0])[:2]
        self_count[re.sub(r"(::\{\{closure\}\})+$", "", inner[0])] += n
        for name in set(path):
            inclusive[name] += n
        by_line[inner] += n
        level = path.count(level_of) if level_of else 0
        if level:
            last = len(path) - 1 - path[::-1].index(level_of)
            by_path[(level, " > ".join(path[last:]))] += n
        else:
            by_path[(0, " > ".join(path) or short(image.symbol(pc)))] += n
        by_level[level] += n

    out = [f"## Instructions: {describe(fig)}", ""]
    out.append(
        f"Counted from QEMU's log, one line an executed instruction: **{total:,}** "
        + ("between the firmware's two readings of its clock" if windowed else "in the whole run")
        + f", against the firmware's own count (`-icount`) of {firmware:,}"
        + (f" ({total - firmware:+,}: the clock's reading on either side of the window, and "
           "SysTick's period)" if windowed else "")
        + f". That is {total / pixels:,.1f} instructions a pixel over {pixels:,} pixels "
        + f"(qemu.sh: {fig.get('instructions_per_pixel')}). The whole run, with start-up, "
        + f"the stack's paint and scan and the report, is {whole:,}. Functions are the "
        + "source's, from the debug information's inline frames, so an inlined function "
        + "keeps its name; the standard library's frames (operators, iterators) count "
        + "for the function of this repository that uses them.")
    out.append("")

    def ranked(counter, limit, cells):
        rows, rest = [], 0
        for i, (key, n) in enumerate(counter.most_common()):
            if i < limit:
                rows.append(cells(key) + [per_pixel(n, pixels), f"{100 * n / total:.1f} %"])
            else:
                rest += n
        if rest:
            rows.append(["(the rest)"] + [""] * (len(rows[0]) - 3)
                        + [per_pixel(rest, pixels), f"{100 * rest / total:.1f} %"])
        return rows

    out += ["### By function: its own instructions and with what it calls", ""]
    rows = []
    # (Leaving out the start of every path: `main`, `run` and the render loop around all.)
    for name, n in [(k, v) for k, v in inclusive.most_common()
                    if v < 0.99 * total or self_count.get(k, 0) > 0.01 * total][:args.top]:
        rows.append([code(name), per_pixel(self_count.get(name, 0), pixels),
                     per_pixel(n, pixels), f"{100 * n / total:.1f} %"])
    out.append(table(rows, ["function", "own instructions/pixel", "with its callees",
                            "share"], "lrrr"))
    if level_of:
        out += ["", f"### By level of `{level_of}` (1: camera rays; each further level one "
                "bounce)", ""]
        rows = [[str(k) if k else "outside it", per_pixel(n, pixels), f"{100 * n / total:.1f} %"]
                for k, n in sorted(by_level.items())]
        out.append(table(rows, ["level", "instructions/pixel", "share"], "lrr"))
    out += ["", "### By call path (from the innermost `" + (level_of or "") + "`, outermost "
            "first; the last function's own instructions)", ""]
    out.append(table(ranked(by_path, args.top, lambda k: [str(k[0]) if k[0] else "",
                                                           code(k[1])]),
                     ["level", "path", "instructions/pixel", "share"], "rlrr"))
    out += ["", "### By source line", ""]
    out.append(table(ranked(by_line, args.top, lambda k: [code(k[0]), code(k[1])]),
                     ["line", "function", "instructions/pixel", "share"], "llrr"))
    out += ["", "### By function in the image (after inlining)", ""]
    out.append(table(ranked(by_symbol, args.top, lambda k: [code(k)]),
                     ["symbol", "instructions/pixel", "share"], "lrr"))
    out += ["", "### The hottest instructions", ""]
    rows = []
    for pc, n in by_pc.most_common(args.top):
        chain = frames.get(pc) or [(short(image.symbol(pc)), "?", False)]
        inner = next((f for f in chain if f[2]), chain[0])
        rows.append([f"`{pc:#x}`", code(image.text.get(pc, "?").split(" <")[0]),
                     code(inner[0]), code(inner[1]), f"{n / pixels:,.2f}"])
    out.append(table(rows, ["address", "instruction", "function", "line", "executions/pixel"],
                     "llllr"))
    out.append("")
    print("\n".join(out))


def prologue(image, start):
    """The stack-changing instructions at the start of the function at `start`."""
    i = bisect.bisect_left(image.addresses, start)
    found = []
    for pc in image.addresses[i:i + 16]:
        text = image.text[pc]
        op = text.split()[0]
        if (op.startswith(("push", "vpush", "stmdb"))
                or re.match(r"^(sub|subs|sub\.w|subw|addi|c\.addi|c\.addi16sp|addi16sp)\s+sp,", text)
                or re.match(r"^(add|sub)\s+sp,\s*(sp,\s*)?#", text)):
            found.append(text)
        if op in ("bl", "blx", "b", "b.w", "bx", "pop", "ret", "jal", "jalr", "j", "call"):
            break
    return "; ".join(found) or "(none)"


def is_call(text):
    op = text.split()[0]
    if op in ("bl", "blx"):
        return True
    # RISC-V: jal/jalr that link into ra (`jal 0x... <f>` is the alias for rd = ra).
    if op in ("jal", "jalr", "call", "c.jal", "c.jalr"):
        fields = text[len(op):].replace(",", " ").split()
        return not (fields and fields[0] in ("zero", "x0"))
    return False


def stack(args):
    image = Image(args.elf, args.root)
    fig = figures(args.figures)
    sp_arm = re.compile(rb"R13=([0-9a-f]{8})")
    sp_riscv = re.compile(rb"x2/sp\s+([0-9a-f]+)")
    handlers = {"SysTick", "HardFault", "DefaultHandler", "_start_trap", "_start_trap_rust"}
    # Each frame: [symbol at the call's target, stack pointer there, return address,
    # whether an exception (not a call) made it]
    frames, lowest, deepest = [], None, None
    pc, pending, previous_symbol = None, None, None
    first_sp = None
    # The initial stack pointer: cortex-m-rt's and riscv-rt's `_stack_start`.
    top_of_stack = image.values.get("_stack_start", 0xFFFFFFFF)
    for line in trace_lines(args.trace):
        if line.startswith(b"Trace"):
            pc = pc_of(line)
            continue
        m = sp_arm.search(line) or sp_riscv.search(line)
        if not m or pc is None:
            continue
        sp = int(m.group(1), 16)
        symbol = image.symbol(pc)
        if not 0 < sp <= top_of_stack:
            pc = None  # before the start-up code sets the stack pointer (RISC-V's boot ROM)
            continue
        if first_sp is None:
            first_sp = top_of_stack
            frames.append([symbol, sp, None, False])
        if pending is not None:
            frames.append([symbol, sp, pending, False])
            pending = None
        elif symbol != previous_symbol and clean(symbol).split("::")[-1] in handlers and not any(
                f[0] == symbol for f in frames):
            frames.append([symbol, sp, None, True])
        while len(frames) > 1:
            top = frames[-1]
            if top[2] is not None and pc == top[2] and sp >= top[1]:
                frames.pop()
            elif top[3] and symbol != top[0] and sp >= top[1]:
                frames.pop()
            else:
                break
        if lowest is None or sp < lowest:
            lowest = sp
            deepest = ([f[:] for f in frames], pc)
        text = image.text.get(pc, "")
        if text and is_call(text):
            pending = image.next_address(pc)
        previous_symbol = symbol
        pc = None
    measured = int(fig["stack_bytes"])
    if lowest is None:
        sys.exit("firmware_profile.py: the trace had no stack pointer")
    peak = first_sp - lowest
    # The firmware scans for the deepest word a store changed, a few bytes off the pointer.
    if abs(peak - measured) > 16:
        sys.exit(f"firmware_profile.py: the lowest stack pointer gives {peak:,} bytes where "
                 f"the firmware measured {measured:,}")
    chain, at = deepest
    out = [f"## Stack: {describe(fig)}", ""]
    out.append(
        f"Followed from QEMU's log of the registers before every instruction. The stack "
        f"pointer starts at `{first_sp:#x}` and is lowest at `{lowest:#x}`: **{peak:,} bytes**; "
        f"the firmware's own measurement of this run (painted, then scanned) is {measured:,}"
        + (" bytes, the same." if peak == measured else
           f" bytes ({measured - peak:+,}: the scan counts whole words below the lowest "
           "pointer that a store reached).")
        + f" The chain of calls at that point, outermost first (the lowest point is at "
        f"`{at:#x}`, in {code(short(image.symbol(at)))}):")
    out.append("")
    rows = []
    for i, (symbol, sp, _ret, exception) in enumerate(chain):
        below = chain[i + 1][1] if i + 1 < len(chain) else lowest
        start = next((s[0] for s in image.symbols if s[2] == symbol), None)
        how = "exception entry" if exception else (
            prologue(image, start) if start is not None else "")
        rows.append([code(short(symbol)), f"`{sp:#x}`", f"{sp - below:,}", code(how)])
    rows.append(["total", "", f"{first_sp - lowest:,}", ""])
    out.append(table(rows, ["frame (function)", "stack pointer at entry", "bytes", "prologue"],
                     "llrl"))
    out.append("")
    print("\n".join(out))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("mode", choices=["instructions", "stack"])
    p.add_argument("--elf", required=True)
    p.add_argument("--figures", required=True, help="qemu.sh's key: value output")
    p.add_argument("--trace", required=True, help="QEMU's log (a pipe)")
    p.add_argument("--top", type=int, default=25)
    p.add_argument("--root", default=".", help="the repository, stripped from source paths")
    args = p.parse_args()
    (instructions if args.mode == "instructions" else stack)(args)


if __name__ == "__main__":
    sys.exit(main())
