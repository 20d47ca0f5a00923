#!/usr/bin/env python3
"""Worst-case stack depth of a bare-metal image from given root functions.

Sources:
  * every <object>.ci file under --ci-root (GCC -fcallgraph-info=su): the frame size of each
    function we compiled ("N bytes (static|dynamic|bounded)") and its direct calls;
  * for functions that have no .ci (newlib, libm, libgcc, libstdc++), the image's disassembly
    (objdump -d): the frame is what the prologue reserves (push {..} = 4 bytes per register,
    vpush {..} = 8 bytes per double register, sub sp, #n) and the calls are its bl/b.w targets.
The depth of a function is its frame plus the deepest of its callees. Inlined code is part of
its caller's frame (that is what GCC reports). Recursion, dynamic frames (alloca, VLAs) and
indirect calls make a bound unsound: they are listed, and --strict makes them an error.

  stack_report.py --objdump arm-none-eabi-objdump --elf app.elf --ci-root build \
      [--map app.map --link-dir DIR] --root main --root 'FlightLoop<.*>::step' \
      [--extra 'exception frame=104'] --out app.stack.txt
With --map, only the .ci files of the objects the map lists are read (a build tree with several
images, each with its own main, would otherwise mix their frames).
A root is a symbol name or a regular expression matched against demangled names.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
SIZE = re.compile(r'\\n(\d+) bytes \((static|dynamic|bounded)\)')


class Graph:
    def __init__(self):
        self.frame = {}      # symbol -> bytes
        self.kind = {}       # symbol -> static | dynamic | bounded | disassembly
        self.calls = {}      # symbol -> set of symbols
        self.name = {}       # symbol -> readable name
        self.indirect = set()

    def add_call(self, caller, callee):
        self.calls.setdefault(caller, set()).add(callee)


def symbol_of(title):
    """A .ci title is the assembler name, prefixed with "file:" for local and COMDAT functions."""
    return title.rsplit(":", 1)[-1]


MAP_OBJECT = re.compile(r"(\S+\.a)\(([^)\s]+\.(?:o|obj))\)|(\S+\.(?:o|obj))\b")


def linked_objects(map_path, link_dir):
    """The objects a linker map says were linked: plain objects as absolute paths, archive
    members as (absolute archive directory, member name)."""
    plain, members = set(), set()
    with open(map_path, encoding="utf-8", errors="replace") as f:
        for line in f:
            for m in MAP_OBJECT.finditer(line):
                if m.group(1):
                    archive = os.path.normpath(os.path.join(link_dir, m.group(1)))
                    members.add((os.path.dirname(archive), m.group(2)))
                else:
                    plain.add(os.path.normpath(os.path.join(link_dir, m.group(3))))
    return plain, members


def ci_belongs(path, plain, members):
    """Whether the .ci file is that of a linked object (<object>.ci sits next to <object>.obj;
    an archive's objects are under the archive's directory)."""
    stem = path[: -len(".ci")]
    if stem + ".obj" in plain or stem + ".o" in plain:
        return True
    return any(os.path.basename(stem + ext) == member and path.startswith(adir + os.sep)
               for adir, member in members for ext in (".obj", ".o"))


def read_ci(graph, root, linked=None):
    for path in glob.glob(os.path.join(root, "**", "*.ci"), recursive=True):
        if "CompilerId" in path:
            continue
        # Other images of the same build tree have functions of the same name (main): with a map,
        # only the objects of this image count.
        if linked is not None and not ci_belongs(os.path.abspath(path), *linked):
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = NODE.search(line)
                if m:
                    symbol, label = symbol_of(m.group(1)), m.group(2)
                    graph.name.setdefault(symbol, label.split("\\n")[0])
                    s = SIZE.search(label)
                    if s:
                        graph.frame[symbol] = int(s.group(1))
                        graph.kind[symbol] = s.group(2)
                    continue
                m = EDGE.search(line)
                if m:
                    caller, callee = symbol_of(m.group(1)), symbol_of(m.group(2))
                    if callee == "__indirect_call":
                        graph.indirect.add(caller)
                    else:
                        graph.add_call(caller, callee)


FUNC = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
PUSH = re.compile(r"\b(push|stmdb)(\.w)?\s+(sp!,\s*)?\{([^}]*)\}")
VPUSH = re.compile(r"\bvpush\s+\{([^}]*)\}")
SUBSP = re.compile(r"\bsub(w|\.w)?\s+sp,\s*(sp,\s*)?#(\d+)")
CALL = re.compile(r"\b(bl|blx|b\.w|b)\s+[0-9a-f]+ <([^>+]+)>")


def register_count(text):
    n = 0
    for part in text.split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(re.sub(r"\D", "", b)) - int(re.sub(r"\D", "", a)) + 1
        elif part:
            n += 1
    return n


def read_disassembly(graph, objdump, elf):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True, capture_output=True,
                         text=True).stdout
    current = None
    prologue = 0
    in_image = set()
    for line in out.splitlines():
        m = FUNC.match(line)
        if m:
            current = m.group(2)
            in_image.add(current)
            prologue = 0
            if current not in graph.frame:
                graph.frame[current] = 0
                graph.kind[current] = "disassembly"
                graph.name.setdefault(current, current)
            continue
        if current is None or graph.kind.get(current) != "disassembly":
            continue
        prologue += 1
        if prologue <= 12:  # the prologue: the first instructions of the function
            p = PUSH.search(line)
            if p:
                graph.frame[current] += 4 * register_count(p.group(4))
            v = VPUSH.search(line)
            if v:
                graph.frame[current] += 8 * register_count(v.group(1))
            s = SUBSP.search(line)
            if s:
                graph.frame[current] += int(s.group(3))
        c = CALL.search(line)
        if c and c.group(2) != current:
            graph.add_call(current, c.group(2))
        if re.search(r"\bblx\s+r\d+|\bbx\s+r(?!14)\d+", line):
            graph.indirect.add(current)
    return in_image


def demangle(symbols):
    try:
        out = subprocess.run(["c++filt"], input="\n".join(symbols), capture_output=True, text=True, check=True).stdout
        return dict(zip(symbols, out.splitlines()))
    except (OSError, subprocess.CalledProcessError):
        return {s: s for s in symbols}


def worst(graph, symbol, in_image, memo, stack, problems):
    if symbol in memo:
        return memo[symbol]
    if symbol in stack:
        problems.add(f"recursion through {graph.name.get(symbol, symbol)}")
        return 0, []
    if graph.kind.get(symbol) == "dynamic":
        problems.add(f"dynamic frame in {graph.name.get(symbol, symbol)}")
    if symbol in graph.indirect:
        problems.add(f"indirect call in {graph.name.get(symbol, symbol)}")
    stack.add(symbol)
    best, best_path = 0, []
    for callee in sorted(graph.calls.get(symbol, ())):
        if callee not in in_image and callee not in graph.frame:
            continue  # built-ins expanded inline, symbols dropped by --gc-sections
        depth, path = worst(graph, callee, in_image, memo, stack, problems)
        if depth > best:
            best, best_path = depth, path
    stack.discard(symbol)
    result = (graph.frame.get(symbol, 0) + best, [symbol] + best_path)
    memo[symbol] = result
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objdump", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--ci-root", required=True)
    ap.add_argument("--root", action="append", required=True)
    ap.add_argument("--extra", action="append", default=[], help="NAME=BYTES added to every total (e.g. an ISR)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--strict", action="store_true")
    ap.add_argument("--map", help="the image's linker map: read only the .ci files of the objects it links")
    ap.add_argument("--link-dir", default=".", help="directory the map's relative object paths are relative to")
    args = ap.parse_args()

    graph = Graph()
    linked = linked_objects(args.map, os.path.abspath(args.link_dir)) if args.map else None
    read_ci(graph, args.ci_root, linked)
    in_image = read_disassembly(graph, args.objdump, args.elf)
    readable = demangle(sorted(in_image))
    extra = [(e.split("=")[0], int(e.split("=")[1])) for e in args.extra]
    extra_total = sum(b for _, b in extra)

    lines = [f"image: {args.elf}", ""]
    problems_all = set()
    failed = False
    for root in args.root:
        roots = [s for s in sorted(in_image) if s == root]
        if not roots:
            pattern = re.compile(root)
            roots = [s for s in sorted(in_image) if pattern.search(readable.get(s, s))]
        if not roots:
            lines.append(f"root {root}: not in the image")
            failed = True
            continue
        for symbol in roots:
            problems = set()
            depth, path = worst(graph, symbol, in_image, {}, set(), problems)
            problems_all |= problems
            lines.append(f"worst stack depth from {readable.get(symbol, symbol)}: {depth} bytes"
                         + (f" (+ {extra_total} = {depth + extra_total} bytes with "
                            + ", ".join(f"{n} {b}" for n, b in extra) + ")" if extra else ""))
            for s in path:
                kind = graph.kind.get(s, "?")
                source = "from .su/.ci" if kind in ("static", "bounded", "dynamic") else "from the prologue"
                lines.append(f"  {graph.frame.get(s, 0):>6} B  {readable.get(s, graph.name.get(s, s))}  ({source})")
            lines.append(f"  (frames from .su/.ci: {sum(1 for s in path if graph.kind.get(s) != 'disassembly')}, "
                         f"from the prologue: {sum(1 for s in path if graph.kind.get(s) == 'disassembly')})")
            for p in sorted(problems):
                lines.append(f"  WARNING: {p}: the bound above does not cover it")
            lines.append("")
    text = "\n".join(lines) + "\n"
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    sys.stdout.write(text)
    if failed or (args.strict and problems_all):
        sys.exit(1)


if __name__ == "__main__":
    main()
