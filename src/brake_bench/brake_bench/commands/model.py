"""`brake-bench model calibrate`: a brake model file calibrated on the user's EMA (and a baseline CEA)."""

from __future__ import annotations

import argparse
from pathlib import Path

HELP = 'Brake model files: calibrate one on EMA of the components and the assembly (and a baseline CEA)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Register calibrate."""
    from brake_bench.cli import comma_list

    sub = parser.add_subparsers(dest='model_action', metavar='ACTION', required=True)
    c = sub.add_parser('calibrate', help='fit a model file to EMA modes; writes it and its correlation table')
    c.add_argument('--components', type=Path, required=True, help='folder: disc/modes.csv, pad/, caliper/, carrier/')
    c.add_argument('--assembly', type=Path, default=None, help='folder with the assembly modes.csv (+ points.yaml)')
    c.add_argument('--baseline-cea', type=Path, default=None, help='baseline CEA unstable modes (YAML or CSV)')
    c.add_argument('--template', type=Path, default=None, help='model file to start from (default: the thesis brake)')
    c.add_argument('--assembly-pressure-bar', type=float, default=2.0, help='brake pressure of the assembly test')
    c.add_argument('--fit', type=comma_list, default=None, help='joint parameters to fit (default pad.modulus_z_pa)')
    c.add_argument('--name', default=None, help='name written into the model file')
    c.add_argument('--out', type=Path, required=True, help='model file to write, e.g. my_brake.yaml')


def run(args: argparse.Namespace) -> int:
    """Run the calibration (errors become one line and exit 2 in the CLI's main)."""
    _calibrate(args)
    return 0


def _calibrate(args: argparse.Namespace) -> None:
    import yaml

    from cea_predictor.ema_inputs import read_baseline_cea, read_components, read_test_modes
    from cea_predictor.errors import CeaError
    from cea_predictor.fe_modes import op2_refusal
    from cea_predictor.model import BrakeModel
    from cea_predictor.model_calibration import DEFAULT_JOINTS, calibrate

    for path in (args.components, args.assembly, args.baseline_cea, args.template):
        if path is not None and path.suffix.lower() == '.op2':
            raise CeaError(op2_refusal(path))
    template = BrakeModel.load(args.template).params
    components = read_components(args.components)
    assembly = read_test_modes(args.assembly) if args.assembly is not None else None
    baseline = read_baseline_cea(args.baseline_cea) if args.baseline_cea is not None else None
    cal = calibrate(
        template,
        components,
        assembly,
        args.assembly_pressure_bar,
        baseline,
        tuple(args.fit) if args.fit is not None else DEFAULT_JOINTS,
    )
    params = dict(cal.params)
    params['name'] = args.name or args.out.stem
    args.out.parent.mkdir(parents=True, exist_ok=True)
    header = (
        f'# Brake model file calibrated by `brake-bench model calibrate` on {args.components}'
        f'{f" and {args.assembly}" if args.assembly else ""}{f" and {args.baseline_cea}" if baseline else ""}.\n'
    )
    args.out.write_text(header + yaml.safe_dump(params, sort_keys=False))
    table = args.out.with_suffix('.correlation.csv')
    lines = ['stage,item,test_hz,model_hz,error_pct,mac,parameter']
    print(f'{"stage":13s} {"item":24s} {"test [Hz]":>10s} {"model [Hz]":>10s} {"error [%]":>9s} {"MAC":>5s}')
    for r in cal.rows:
        mac = f'{r.mac:.3f}' if r.mac is not None else ''
        lines.append(f'{r.stage},{r.item},{r.test_hz:.2f},{r.model_hz:.2f},{r.error_pct:.3f},{mac},{r.parameter}')
        print(f'{r.stage:13s} {r.item:24s} {r.test_hz:10.1f} {r.model_hz:10.1f} {r.error_pct:9.2f} {mac:>5s}')
    table.write_text('\n'.join(lines) + '\n')
    if assembly is not None and assembly.shapes is not None:
        _plot_mac(params, assembly, args.assembly_pressure_bar, args.out.with_suffix('.mac.png'))
    for p, (a, b) in cal.fitted.items():
        print(f'fitted {p}: {a:.4g} -> {b:.4g} ({100 * (b / a - 1):+.1f} %)')
    for n in cal.notes:
        print(n)
    print(f'wrote {args.out} and {table}')


def _plot_mac(params: dict, assembly, pressure_bar: float, path: Path) -> None:
    """MAC of the assembly test modes against the calibrated model's modes at the measured points (PNG)."""
    from cea_predictor.brake_modes import assembly_modes
    from cea_predictor.model import BrakeModel
    from modal_analysis.mac import mac_matrix
    from modal_analysis.outputs import plot_mac

    top = 1.1 * float(assembly.frequencies_hz.max())
    modes = assembly_modes(BrakeModel(params), pressure_bar, assembly.angles_rad, top)
    seen = modes.disc_participation >= 0.3
    assert modes.shapes is not None  # the test's angles were given
    mac = mac_matrix(assembly.shapes, modes.shapes[:, seen])
    rows = [f'test {f:.0f} Hz' for f in assembly.frequencies_hz]
    cols = [f'model {f:.0f} Hz' for f in modes.frequencies_hz[seen]]
    plot_mac(mac, path, rows, cols, 'MAC: assembly test modes vs calibrated model (disc rim points)')
    print(f'wrote {path}')
