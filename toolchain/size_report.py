# SPDX-License-Identifier: MIT
"""Size and worst-case stack report for a felis Cortex-M image (runs POST_BUILD on every image).

  python3 size_report.py --elf IMG.elf [--fpu] [--json OUT] [--objects OBJ...]

Flash = every allocated section that is loaded from flash (vectors, text, rodata, exidx, the
.data load image); RAM = .data + .bss + the reserved main stack (.stack) + heap (always 0).

Max stack: the deepest path of the static call graph, with
  - per-function frame sizes from GCC's -fstack-usage / -fcallgraph-info=su output (.ci files
    next to the objects given with --objects), falling back to the function prologue in the
    disassembly (push/stmdb/vpush/sub sp) for library code (libgcc, newlib) that has no .ci;
  - call edges from the disassembly of the linked image (bl/blx, and b/b.w to the start of
    another function = tail call), so the graph is what was actually linked after inlining
    and --gc-sections;
  - indirect calls (blx/bx through a register) conservatively reaching every address-taken
    function (a word equal to its Thumb address found in the loaded image, vectors excluded).
Worst case = Reset_Handler path + the deepest interrupt handler + the deepest fault handler
(a fault may preempt an interrupt), each with its hardware frame (32 bytes, 104 with the lazily
stacked FP context on an FPU build); interrupts share one priority, so they do not nest. The build fails if that exceeds the reserved stack, if the graph recurses, or if a
function's frame is dynamic (alloca/VLA).
"""
import argparse
import json
import os
import re
import subprocess
import sys

FLASH_BUDGET_B = 64 * 1024
RAM_BUDGET_B = 8 * 1024
TOOL = os.environ.get("FELIS_CROSS_PREFIX", "arm-none-eabi-")


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def sections(elf):
    """name -> (size, flags) for allocated sections, via readelf -S -W."""
    out = {}
    for line in run(TOOL + "readelf", "-S", "-W", elf).splitlines():
        m = re.match(r"\s*\[\s*\d+\]\s+(\S+)\s+\S+\s+([0-9a-f]+)\s+([0-9a-f]+)\s+([0-9a-f]+)"
                     r"\s+\S+\s+(\S*)", line)
        if m:
            out[m.group(1)] = (int(m.group(4), 16), m.group(5), int(m.group(2), 16))
    return out


def symbols(elf):
    """(functions: addr -> name, all: name -> (addr, size))."""
    funcs, allsyms = {}, {}
    for line in run(TOOL + "nm", "-S", elf).splitlines():
        parts = line.split()
        if len(parts) == 4:
            addr, size, kind, name = int(parts[0], 16), int(parts[1], 16), parts[2], parts[3]
        elif len(parts) == 3:
            addr, size, kind, name = int(parts[0], 16), 0, parts[1], parts[2]
        else:
            continue
        allsyms[name] = (addr, size)
        if kind in "tTwW" and not name.startswith("$"):
            funcs.setdefault(addr & ~1, name)
    return funcs, allsyms


def read_ci(objects):
    """Frame bytes per assembler name from -fcallgraph-info=su files; dynamic frames flagged."""
    frames, dynamic = {}, set()
    node_re = re.compile(r'node: \{ title: "([^"]+)" label: "[^"]*\\n(\d+) bytes \(([^)]*)\)')
    for obj in objects:
        base = os.path.splitext(obj)[0] if obj.endswith((".o", ".obj")) else obj
        for ci in (base + ".ci", obj + ".ci"):
            if os.path.exists(ci):
                with open(ci, encoding="utf-8", errors="replace") as f:
                    for m in node_re.finditer(f.read()):
                        # Local (static, anonymous-namespace) functions are "file:name".
                        name = m.group(1).rsplit(":", 1)[-1]
                        frames[name] = max(frames.get(name, 0), int(m.group(2)))
                        if m.group(3).startswith("dynamic") and "bounded" not in m.group(3):
                            dynamic.add(name)
                break
    return frames, dynamic


PUSH_RE = re.compile(r"\b(push(?:\.w)?|stmdb(?:\.w)?\s+sp!,)\s*\{([^}]*)\}")
VPUSH_RE = re.compile(r"\bvpush\s*\{([^}]*)\}")
SUBSP_RE = re.compile(r"\bsub(?:\.w|w)?\s+sp,\s*(?:sp,\s*)?#(\d+)")
CALL_RE = re.compile(r"\b(bl|blx|b|b\.w|b\.n)\s+([0-9a-f]+)\s+<([^>+]+)>")
INDIRECT_RE = re.compile(r"\b(blx|bx)\s+(r\d+|ip|sl|fp)\b")


def reg_count(reglist):
    n = 0
    for part in reglist.split(","):
        part = part.strip()
        m = re.match(r"([a-z]+)(\d+)-[a-z]+(\d+)", part)
        n += int(m.group(3)) - int(m.group(2)) + 1 if m else (1 if part else 0)
    return n


def disassemble(elf, funcs):
    """name -> {calls, indirect, prologue_bytes} from objdump of the linked image."""
    info, cur, n_insn = {}, None, 0
    head_re = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
    for line in run(TOOL + "objdump", "-d", "--no-show-raw-insn", elf).splitlines():
        m = head_re.match(line)
        if m:
            addr = int(m.group(1), 16)
            cur = funcs.get(addr, m.group(2))
            info.setdefault(cur, {"calls": set(), "indirect": False, "prologue": 0})
            n_insn = 0
            continue
        if cur is None or ":\t" not in line:
            continue
        insn = line.split(":\t", 1)[1]
        n_insn += 1
        fi = info[cur]
        m = CALL_RE.search(insn)
        if m:
            target = int(m.group(2), 16)
            callee = funcs.get(target)
            if callee and callee != cur and (m.group(1) in ("bl", "blx") or target in funcs):
                fi["calls"].add(callee)
        elif INDIRECT_RE.search(insn) and "lr" not in insn:
            fi["indirect"] = True
        if n_insn <= 8:  # prologue only
            pm, vm, sm = PUSH_RE.search(insn), VPUSH_RE.search(insn), SUBSP_RE.search(insn)
            if pm:
                fi["prologue"] += 4 * reg_count(pm.group(2))
            if vm:
                fi["prologue"] += 8 * reg_count(vm.group(1)) if "d" in vm.group(1) else \
                    4 * reg_count(vm.group(1))
            if sm:
                fi["prologue"] += int(sm.group(1))
    return info


def loaded_words(elf, secs):
    """All 32-bit little-endian words of the loaded flash sections except the vector table."""
    words = set()
    for name in secs:
        if name in (".isr_vector", ".stack", ".bss", ".heap") or not name.startswith("."):
            continue
        if "A" not in secs[name][1]:
            continue
        hexdump = run(TOOL + "objdump", "-s", "-j", name, elf)
        data = bytearray()
        for line in hexdump.splitlines():
            m = re.match(r"^ [0-9a-f]+ ((?:[0-9a-f]{1,8} ?){1,4})", line)
            if m:
                data += bytes.fromhex(m.group(1).replace(" ", ""))
        for i in range(0, len(data) - 3, 2):
            words.add(int.from_bytes(data[i:i + 4], "little"))
    return words


def vector_handlers(elf, funcs):
    """(fault handlers: vector slots 2-6, other handlers: SVC/PendSV/SysTick/IRQs)."""
    out = run(TOOL + "objdump", "-s", "-j", ".isr_vector", elf)
    data = bytearray()
    for line in out.splitlines():
        m = re.match(r"^ [0-9a-f]+ ((?:[0-9a-f]{1,8} ?){1,4})", line)
        if m:
            data += bytes.fromhex(m.group(1).replace(" ", ""))
    faults, others = set(), set()
    for slot in range(2, len(data) // 4):  # slot 0 is the initial SP, 1 the reset handler
        addr = int.from_bytes(data[4 * slot:4 * slot + 4], "little")
        if addr & 1 and (addr & ~1) in funcs:
            (faults if slot <= 6 else others).add(funcs[addr & ~1])
    return sorted(faults), sorted(others)


def short_names(names):
    """Demangled names without parameter lists, for the one-line report (c++filt if present)."""
    try:
        out = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True,
                             text=True, check=True).stdout.splitlines()
    except (OSError, subprocess.CalledProcessError):
        return names
    if len(out) != len(names):
        return names
    return [n.split("(")[0].replace("felis::", "") for n in out]


def max_stack(root, graph, frame, memo, path, problems):
    if root in memo:
        return memo[root]
    if root in path:
        problems.append("recursion: " + " -> ".join(path[path.index(root):] + [root]))
        return 0, [root]
    path.append(root)
    best, best_path = 0, []
    for callee in sorted(graph.get(root, ())):
        depth, sub = max_stack(callee, graph, frame, memo, path, problems)
        if depth > best:
            best, best_path = depth, sub
    path.pop()
    memo[root] = (frame(root) + best, [root] + best_path)
    return memo[root]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elf", required=True)
    ap.add_argument("--fpu", action="store_true", help="exception frames may carry FP context")
    ap.add_argument("--json", help="also write the figures to this file")
    ap.add_argument("--objects", nargs="*", default=[])
    ap.add_argument("--budget", action="store_true",
                    help="fail if flash or RAM exceed the small-part budget (64 KiB / 8 KiB)")
    args = ap.parse_args()

    secs = sections(args.elf)
    size = lambda n: secs.get(n, (0, "", 0))[0]
    data_b, bss_b, stack_b, heap_b = size(".data"), size(".bss"), size(".stack"), size(".heap")
    flash_b = sum(s for n, (s, fl, addr) in secs.items()
                  if "A" in fl and addr < 0x20000000) + data_b
    ram_b = data_b + bss_b + stack_b + heap_b

    funcs, allsyms = symbols(args.elf)
    frames, dynamic = read_ci(args.objects)
    info = disassemble(args.elf, funcs)
    taken = {funcs[w & ~1] for w in loaded_words(args.elf, secs) if w & 1 and (w & ~1) in funcs}
    # Exception handlers are entered by the hardware only and main by Reset_Handler only; their
    # addresses can appear as literals outside the vector table, but no software pointer calls
    # them (a policy-selector virtual call would otherwise make the graph recurse).
    taken = {n for n in taken if not n.endswith("_Handler") and n != "main"}
    graph = {}
    for name, fi in info.items():
        graph[name] = set(fi["calls"]) | (taken - {name} if fi["indirect"] else set())
    estimated = set()

    def frame(name):
        if name in frames:
            return frames[name]
        estimated.add(name)
        return info.get(name, {}).get("prologue", 0)

    problems = [f"dynamic stack frame: {n}" for n in sorted(dynamic) if n in info]
    memo = {}
    main_depth, main_path = max_stack("Reset_Handler", graph, frame, memo, [], problems)
    hw_frame = 104 if args.fpu else 32

    def deepest(handlers):
        best, best_path = 0, []
        for h in handlers:
            d, p = max_stack(h, graph, frame, memo, [], problems)
            if d + hw_frame > best:
                best, best_path = d + hw_frame, p
        return best, best_path

    # One interrupt priority level, plus a fault (higher priority) that may hit inside it.
    fault_faults, other_handlers = vector_handlers(args.elf, funcs)
    irq_depth, irq_path = deepest(other_handlers)
    fault_depth, fault_path = deepest(fault_faults)
    isr_depth = irq_depth + fault_depth
    isr_path = irq_path[:2] + ["|"] + fault_path[:3]
    worst_b = main_depth + isr_depth

    name = os.path.basename(args.elf)
    print(f"size: {name}: flash {flash_b} B ({100.0 * flash_b / FLASH_BUDGET_B:.1f}% of "
          f"{FLASH_BUDGET_B // 1024} KB), RAM {ram_b} B = data {data_b} + bss {bss_b} + stack "
          f"{stack_b} + heap {heap_b} ({100.0 * ram_b / RAM_BUDGET_B:.1f}% of "
          f"{RAM_BUDGET_B // 1024} KB)")
    main_names = short_names(main_path[:8])
    isr_names = short_names(isr_path)
    print(f"size: {name}: max stack {worst_b} B of {stack_b} reserved = main {main_depth} "
          f"[{' > '.join(main_names)}{' > ...' if len(main_path) > 8 else ''}] + ISR "
          f"{isr_depth} (IRQ {irq_depth} + fault {fault_depth}, each incl. a {hw_frame} B hw frame) "
          f"[{' > '.join(isr_names)}]")
    used_est = sorted(n for n in estimated if n in set(main_path) | set(isr_path))
    if used_est:
        print(f"size: {name}: frames from prologue (no .ci): {', '.join(used_est[:8])}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"elf": name, "flash_b": flash_b, "ram_b": ram_b, "data_b": data_b,
                       "bss_b": bss_b, "stack_reserved_b": stack_b, "heap_b": heap_b,
                       "max_stack_b": worst_b, "main_stack_b": main_depth,
                       "isr_stack_b": isr_depth, "main_path": main_path}, f, indent=1)
    if worst_b > stack_b:
        problems.append(f"worst-case stack {worst_b} B exceeds the {stack_b} B reserved")
    if heap_b != 0:
        problems.append(f"heap is {heap_b} B, must be 0")
    if args.budget and flash_b > FLASH_BUDGET_B:
        problems.append(f"flash {flash_b} B exceeds the {FLASH_BUDGET_B} B budget")
    if args.budget and ram_b > RAM_BUDGET_B:
        problems.append(f"RAM {ram_b} B exceeds the {RAM_BUDGET_B} B budget")
    for p in problems:
        print(f"size: {name}: ERROR {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
