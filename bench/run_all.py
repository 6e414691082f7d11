"""Run every benchmark under bench/ (bench_*.py) and write their output, with the machine's facts, to a report."""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

HERE = Path(__file__).resolve().parent


def machine_facts() -> str:
    """CPU model, cores, memory and Python of this machine, for the header of the results."""
    cpu = 'unknown CPU'
    cpuinfo = Path('/proc/cpuinfo')
    if cpuinfo.exists():
        for line in cpuinfo.read_text().splitlines():
            if line.startswith('model name'):
                cpu = line.split(':', 1)[1].strip()
                break
    mem_gib = os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30
    return (
        f'{cpu}, {os.cpu_count()} cores, {mem_gib:.0f} GiB RAM, Python {platform.python_version()}, '
        f'{platform.system()} {platform.release()}'
    )


def main(argv: list[str]) -> int:
    """Run the benchmarks named on the command line (default: all) and write bench/results/latest.md."""
    scripts = sorted(HERE.glob('bench_*.py'))
    if argv:
        scripts = [s for s in scripts if any(name in s.stem for name in argv)]
    out_dir = HERE / 'results'
    out_dir.mkdir(exist_ok=True)
    lines = [f'# Benchmark results {datetime.now(UTC):%Y-%m-%d %H:%M} UTC', '', f'Machine: {machine_facts()}', '']
    failed = 0
    for script in scripts:
        print(f'== {script.name}', flush=True)
        start = time.monotonic()
        proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, check=False)
        wall = time.monotonic() - start
        print(proc.stdout, end='', flush=True)
        if proc.returncode != 0:
            failed += 1
            print(proc.stderr, file=sys.stderr)
        status = 'ok' if proc.returncode == 0 else f'FAILED (exit {proc.returncode})'
        lines += [f'## {script.name} ({status}, {wall:.1f} s wall)', '', '```', proc.stdout.rstrip(), '```', '']
    (out_dir / 'latest.md').write_text('\n'.join(lines) + '\n')
    print(f'results written to {out_dir / "latest.md"}')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
