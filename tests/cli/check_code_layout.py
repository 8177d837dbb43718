#!/usr/bin/env python3
"""check_code_layout.py BINARY HOT_SECTIONS: trailercert-sdp's code is laid out as hot-sections.txt
lists it (tools/trailercert-sdp/order_sections.py, tools/CMakeLists.txt).  At least half the listed
functions must be in the binary (a list made before a refactoring goes stale gradually; it is
regenerated with the data the benchmark uses).  Of those, at least 90 % lie together, in a stretch of at most 1.5 times their total
size (the rest come from archives compiled without a section per function, such as libgomp,
which the linker cannot move), and at least 95 % of consecutive ones there follow each other in
the listed order.  Exit 1 with the numbers otherwise."""
import bisect
import subprocess
import sys

binary, listing = sys.argv[1], sys.argv[2]
listed = [l.strip()[len(".text."):] for l in open(listing)
          if l.startswith(".text.") and "*" not in l and not l.startswith(".text.startup")]
address, size = {}, {}
for line in subprocess.run(["nm", "-S", binary], capture_output=True, text=True, check=True).stdout.splitlines():
    parts = line.split(" ", 3)
    if len(parts) == 4 and parts[2] in "tTwW" and parts[0] and parts[1]:
        address.setdefault(parts[3], int(parts[0], 16))
        size.setdefault(parts[3], int(parts[1], 16))
found = [n for n in dict.fromkeys(listed) if n in address]
if len(found) < 0.5 * len(listed) or len(found) < 100:
    sys.exit(f"check_code_layout: only {len(found)} of the {len(listed)} listed functions are in {binary}")
total = sum(size[n] for n in {address[n]: n for n in found}.values())  # aliases count once
window = int(1.5 * total)
starts = sorted(address[n] for n in found)
count, begin = max((bisect.bisect_right(starts, a + window) - i, a) for i, a in enumerate(starts))
together = [address[n] for n in found if begin <= address[n] <= begin + window]
in_order = sum(1 for a, b in zip(together, together[1:]) if b >= a) / max(1, len(together) - 1)
print(f"{len(found)} listed functions ({total / 1024:.0f} KiB): {len(together)} within {window / 1024:.0f} KiB, "
      f"{100 * in_order:.1f} % of those in the listed order")
if len(together) < 0.9 * len(found) or in_order < 0.95:
    sys.exit("check_code_layout: the code is not laid out by the list")
