#!/usr/bin/env python3
"""Flash and RAM of a bare-metal image, per memory region, from `objdump -h`.

Flash: every section with contents that is loaded (its load address, LMA, in a flash region):
code, read-only data, the vector table and the initial values of .data.
RAM: every allocated section whose run address (VMA) is in a RAM region: .data, .bss, the
reserved stack. Fails (exit 1) when a budget is given and exceeded.

  image_report.py --objdump arm-none-eabi-objdump --elf app.elf --out app.size.txt \
      --flash FLASH:0x08000000:0x200000 --ram DTCM:0x20000000:0x20000 [--flash-budget N] [--ram-budget N]
"""
import argparse
import re
import subprocess
import sys


def parse_region(text):
    name, start, size = text.split(":")
    return name, int(start, 0), int(size, 0)


def sections(objdump, elf):
    out = subprocess.run([objdump, "-h", elf], check=True, capture_output=True, text=True).stdout
    lines = out.splitlines()
    result = []
    for i, line in enumerate(lines):
        m = re.match(r"\s*\d+\s+(\S+)\s+([0-9a-f]+)\s+([0-9a-f]+)\s+([0-9a-f]+)", line)
        if not m:
            continue
        flags = lines[i + 1].strip() if i + 1 < len(lines) else ""
        result.append({
            "name": m.group(1), "size": int(m.group(2), 16), "vma": int(m.group(3), 16),
            "lma": int(m.group(4), 16), "flags": flags})
    return result


def within(address, region):
    _, start, size = region
    return start <= address < start + size


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objdump", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--flash", action="append", default=[], type=parse_region)
    ap.add_argument("--ram", action="append", default=[], type=parse_region)
    ap.add_argument("--flash-budget", type=int)
    ap.add_argument("--ram-budget", type=int)
    args = ap.parse_args()

    secs = [s for s in sections(args.objdump, args.elf) if "ALLOC" in s["flags"] and s["size"] > 0]
    report = [f"image: {args.elf}", ""]
    flash_total = 0
    report.append("flash (loaded contents, by load address):")
    for region in args.flash:
        used = [s for s in secs if "LOAD" in s["flags"] and "CONTENTS" in s["flags"] and within(s["lma"], region)]
        total = sum(s["size"] for s in used)
        flash_total += total
        parts = ", ".join(f"{s['name']} {s['size']}" for s in used)
        report.append(f"  {region[0]:<10} {total:>8} B of {region[2]:>8} B  ({parts})")
    ram_total = 0
    ram_static = 0
    report.append("RAM (by run address):")
    for region in args.ram:
        used = [s for s in secs if within(s["vma"], region)]
        total = sum(s["size"] for s in used)
        ram_total += total
        ram_static += sum(s["size"] for s in used if "stack" not in s["name"])
        parts = ", ".join(f"{s['name']} {s['size']}" for s in used)
        report.append(f"  {region[0]:<10} {total:>8} B of {region[2]:>8} B  ({parts})")
    report.append("")
    report.append(f"flash total: {flash_total} B ({flash_total / 1024:.1f} KiB)")
    report.append(f"RAM total: {ram_total} B ({ram_total / 1024:.1f} KiB), of which static data "
                  f"(.data + .bss) {ram_static} B ({ram_static / 1024:.1f} KiB) and the rest reserved stack")
    failed = []
    if args.flash_budget is not None:
        report.append(f"flash budget: {args.flash_budget} B ({args.flash_budget // 1024} KiB): "
                      + ("ok" if flash_total <= args.flash_budget else "EXCEEDED"))
        if flash_total > args.flash_budget:
            failed.append("flash")
    if args.ram_budget is not None:
        report.append(f"RAM budget (static data + reserved stack): {args.ram_budget} B ({args.ram_budget // 1024} KiB): "
                      + ("ok" if ram_total <= args.ram_budget else "EXCEEDED"))
        if ram_total > args.ram_budget:
            failed.append("RAM")
    text = "\n".join(report) + "\n"
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    sys.stdout.write(text)
    if failed:
        sys.stderr.write(f"image_report.py: {' and '.join(failed)} budget exceeded\n")
        sys.exit(1)


if __name__ == "__main__":
    main()
