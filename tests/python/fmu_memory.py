"""Resident memory of a process that does what an FMI user's design-of-experiments loop does:
`fmpy.simulate_fmu` of one FMU, again and again (each call loads the FMU's library,
instantiates, steps, frees and unloads it).

    python tests/python/fmu_memory.py FMU --warmup 20 --calls 200 400 [--stop-time 0.01]
    python tests/python/fmu_memory.py SSP --ssp PARAMETERS.ssv --warmup 5 --calls 50

(the second: fmpy's `simulate_ssp` of the closed loop, which loads both FMUs each call)

prints one JSON object: the resident memory [bytes] after the warm-up and after each count of
calls, and their growth. Run in a process of its own (tests/python/test_fmu_memory.py does),
so that nothing else the process does moves its memory.
"""
import argparse
import ctypes
import gc
import json
import os
import sys


def rss_bytes():
    """Resident set size of this process [bytes] (Linux: /proc/self/statm), after a garbage
    collection."""
    gc.collect()
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE")


class Mallinfo2(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in
                ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks", "fordblks",
                 "keepcost")]


def malloc_in_use_bytes():
    """Bytes that glibc's malloc has handed out and not had back (mallinfo2: uordblks + hblkhd):
    what an FMU that keeps memory keeps, whatever the heap's fragmentation."""
    gc.collect()
    f = ctypes.CDLL("libc.so.6").mallinfo2
    f.restype = Mallinfo2
    m = f()
    return m.uordblks + m.hblkhd


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fmu")
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--calls", type=int, nargs="+", default=[200, 400])
    ap.add_argument("--stop-time", type=float, default=0.01)
    ap.add_argument("--step-size", type=float, default=0.001)
    ap.add_argument("--ssp", metavar="SSV", help="FMU is an SSP: simulate_ssp it with this parameter set")
    args = ap.parse_args(argv)
    from fmpy import simulate_fmu

    if args.ssp:
        from fmpy.ssp.simulation import simulate_ssp
        from fmpy.ssp.ssd import read_ssv
        params = read_ssv(args.ssp)

        def once():
            simulate_ssp(args.fmu, stop_time=args.stop_time, step_size=args.step_size, parameter_set=params)
    else:
        def once():
            simulate_fmu(args.fmu, stop_time=args.stop_time, step_size=args.step_size,
                         output_interval=args.step_size)

    for _ in range(args.warmup):
        once()
    base, base_malloc = rss_bytes(), malloc_in_use_bytes()
    done, after, after_malloc = 0, {}, {}
    for n in sorted(args.calls):
        while done < n:
            once()
            done += 1
        after[str(n)] = rss_bytes()
        after_malloc[str(n)] = malloc_in_use_bytes()
    print(json.dumps({
        "fmu": args.fmu,
        "warmup": args.warmup,
        "rss_after_warmup_bytes": base,
        "rss_after_bytes": after,
        "growth_bytes": {n: v - base for n, v in after.items()},
        "malloc_growth_bytes": {n: v - base_malloc for n, v in after_malloc.items()},
    }))


if __name__ == "__main__":
    main(sys.argv[1:])
