"""`brake-bench gap`: diagnose the sim-to-real gap of a measured campaign, or validate the method blind."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gap_diagnosis.diagnosis import DiagnosisConfig
    from gap_diagnosis.prediction import EffectInfo, SolveFn
    from gap_diagnosis.simulation.campaign import MatrixStep
    from gap_diagnosis.validation.validate import TrialResult, Validation

HELP = 'Sim-to-real gap: diagnose a measured campaign against the CEA (diagnose), or validate the method blind.'

DEFAULT_VALIDATION_MATRIX = Path('config/gap/validation_matrix.yaml')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Sub-subcommands diagnose and validate."""
    sub = parser.add_subparsers(dest='gap_command', metavar='ACTION', required=True)
    d = sub.add_parser(
        'diagnose',
        help='diagnose measured runs: gap.json, report and plots',
        description='Match the baseline CEA to measured squeal, localise the gap, fit each candidate '
        'effect on training runs and rank them on held-out runs.',
    )
    d.add_argument(
        '--measured',
        nargs='+',
        type=Path,
        required=True,
        help='analysis directories (events.csv + runs.csv from `brake-bench analyze`), events.csv '
        'files, or bags (analysed first)',
    )
    d.add_argument('--out', type=Path, required=True, help='output directory')
    _common(d)
    v = sub.add_parser(
        'validate',
        help='blind validation on simulated campaigns: accuracy, false attributions',
        description='Simulate campaigns with a randomly drawn effect (withheld), diagnose, score.',
    )
    v.add_argument('--trials', type=int, default=60, help='number of trials (default: %(default)s)')
    v.add_argument('--seed', type=int, default=1, help='seed of the trial draw (default: %(default)s)')
    v.add_argument('--out', type=Path, required=True, help='output directory')
    v.add_argument(
        '--matrix',
        type=Path,
        default=DEFAULT_VALIDATION_MATRIX,
        help='campaign matrix of every trial (default: %(default)s)',
    )
    v.add_argument('--workers', type=int, default=1, help='trials run in this many processes (default: 1)')
    v.add_argument(
        '--signal-trials',
        type=int,
        default=0,
        help='also run this many candidate trials at signal level: the simulated bench plant renders '
        'the microphone, the squeal detector finds the events (default: %(default)s)',
    )
    _common(v)


def _common(p: argparse.ArgumentParser) -> None:
    # defaults live in gap_diagnosis.diagnosis.DiagnosisConfig (not imported here: --help stays fast)
    p.add_argument(
        '--tolerance',
        type=float,
        default=None,
        help='matching tolerance, fraction of the predicted frequency (default: 0.05)',
    )
    p.add_argument('--candidates', default='', help='comma-separated candidate effects (default: all candidates)')
    p.add_argument(
        '--grid-size', type=int, default=None, help='parameter values fitted over per candidate (default: 5)'
    )
    p.add_argument('--bootstrap', type=int, default=None, help='bootstrap resamples (default: 300)')
    p.add_argument('--no-forward', action='store_true', help='do not try a second effect')
    p.add_argument(
        '--min-disc-participation',
        type=float,
        default=0.0,
        help='only unstable modes with at least this disc share count as predicted squeal '
        '(the disc radiates; default: %(default)s = every unstable mode)',
    )
    p.add_argument(
        '--band-hz',
        type=_band,
        default=None,
        metavar='LOW:HIGH',
        help='detector band [Hz]: only unstable modes inside it count as predicted squeal (default: the '
        "data's band from summary.json, else SAE J2521 1250:16000)",
    )
    p.add_argument('--quiet', action='store_true', help='no progress on stderr')


def _band(text: str) -> tuple[float, float]:
    """'1250:16000' -> (1250.0, 16000.0); checked for order and sign by DiagnosisConfig."""
    low, sep, high = text.partition(':')
    try:
        if not sep:
            raise ValueError
        return float(low), float(high)
    except ValueError:
        msg = f'--band-hz must be LOW:HIGH in Hz (for example 1250:16000), got {text!r}'
        raise argparse.ArgumentTypeError(msg) from None


def _config(args: argparse.Namespace, seed: int = 0) -> DiagnosisConfig:
    from dataclasses import replace

    from gap_diagnosis.diagnosis import DiagnosisConfig

    cands = tuple(x.strip() for x in args.candidates.split(',') if x.strip()) or None
    c = DiagnosisConfig(
        forward_selection=not args.no_forward,
        candidates=cands,
        seed=seed,
        min_disc_participation=args.min_disc_participation,
        band_hz=args.band_hz,
    )
    if args.tolerance is not None:
        c = replace(c, tolerance_rel=args.tolerance)
    if args.grid_size is not None:
        c = replace(c, grid_size=args.grid_size)
    if args.bootstrap is not None:
        c = replace(c, bootstrap=args.bootstrap)
    return c


def run(args: argparse.Namespace) -> int:
    """Dispatch to diagnose or validate; 2 on bad input (message names the field), 0 on success."""
    from brake_bench.commands.analyze import check_out_dir

    check_out_dir(args.out)
    if args.gap_command == 'diagnose':
        return _diagnose(args)
    return _validate(args)


def _is_bag(p: Path) -> bool:
    return p.suffix == '.mcap' or (p.is_dir() and (p / 'metadata.yaml').is_file())


def _diagnose(args: argparse.Namespace) -> int:
    from brake_bench.errors import BenchError
    from gap_diagnosis.diagnosis import diagnose
    from gap_diagnosis.inputs import read_campaign
    from gap_diagnosis.prediction import engine_solver
    from gap_diagnosis.report import diagnosis_report as report

    missing = [p for p in args.measured if not p.exists()]
    if missing:
        msg = f'--measured {", ".join(map(str, missing))}: no such file or folder'
        raise BenchError(msg)
    out: Path = args.out
    measured: list[Path] = []
    for i, p in enumerate(args.measured):
        if _is_bag(p):
            from brake_bench.cli import main as cli_main

            out.mkdir(parents=True, exist_ok=True)
            target = out / f'analysis_{i}'
            _say(args, f'analysing bag {p} -> {target}')
            rc = cli_main(['analyze', str(p), '--out', str(target)])
            if rc:
                msg = f'analysing {p} failed (exit {rc}; the reason is above)'
                raise BenchError(msg)
            measured.append(target)
        else:
            measured.append(p)
    config = _config(args)
    campaign = read_campaign(measured, config.tolerance_rel)
    _say(args, f'{len(campaign)} runs, {int(campaign.squeal().sum())} with squeal, {len(campaign.events)} events')
    solve, effects = engine_solver()
    d = diagnose(campaign, solve, effects, config, progress=None if args.quiet else _progress)
    out.mkdir(parents=True, exist_ok=True)
    files = report.write(d, out, [str(p) for p in args.measured])
    dec = d.decision
    verdict = ' + '.join(dec.identified) if dec.identified else 'none of the candidates'
    print(f'identified: {verdict} ({dec.reason})')
    if d.comparison is not None:
        s = d.comparison.shrink
        print(
            f'held-out shrink: frequency error {s["frequency_error"].value:+.0%}, 1-F1 {s["one_minus_f1"].value:+.0%}'
            f', gap score {s["score"].value:+.0%}'
        )
    print(f'wrote {files["gap.json"]} and {files["report"]} ({d.elapsed_s:.1f} s, {d.n_solves} solves)')
    return 0


def _validate(args: argparse.Namespace) -> int:
    import json

    from brake_bench.errors import BenchError
    from gap_diagnosis.prediction import engine_solver
    from gap_diagnosis.simulation.campaign import load_matrix
    from gap_diagnosis.validation.report import write_validation
    from gap_diagnosis.validation.validate import validate

    if args.trials < 1:
        msg = f'--trials {args.trials} must be >= 1'
        raise BenchError(msg)
    steps = load_matrix(args.matrix)
    solve, effects = engine_solver()
    n_runs = sum(s.repeats for s in steps)
    _say(args, f'{args.trials} blind trials of {n_runs} brake applications each ({args.matrix})')
    done = [0]

    def on_trial(r: TrialResult) -> None:
        done[0] += 1
        if not args.quiet:
            mark = 'ok ' if r.correct else 'BAD'
            print(
                f'  [{done[0]:3d}/{args.trials}] {mark} true {r.spec.effect} = {r.spec.value:.4g} -> '
                f'{r.top1} (oracle share {r.oracle_share:.2f}, {r.elapsed_s:.1f} s)',
                file=sys.stderr,
                flush=True,
            )

    config = _config(args)
    v = validate(args.trials, args.seed, steps, solve, effects, config, progress=on_trial, workers=args.workers)
    meta: dict[str, object] = {
        'matrix': str(args.matrix),
        'seed': args.seed,
        'level': 'event',
        'engine_revision': _revision(),
    }
    files = write_validation(v, args.out, effects, meta)
    s = v.summary
    print(json.dumps(s, indent=2))
    print(f'wrote {files["json"]} and {files["report"]}')
    if args.signal_trials > 0:
        sv = _signal_trials(args, v, steps, solve, effects, config)
        sfiles = write_validation(sv, args.out / 'signal', effects, {**meta, 'level': 'signal'})
        print(json.dumps(sv.summary, indent=2))
        print(f'wrote {sfiles["json"]} and {sfiles["report"]}')
    return 0


def _signal_trials(
    args: argparse.Namespace,
    v: Validation,
    steps: list[MatrixStep],
    solve: SolveFn,
    effects: dict[str, EffectInfo],
    config: DiagnosisConfig,
) -> Validation:
    """Re-run the first candidate trials at signal level: plant volts through the real squeal detector."""
    from dataclasses import replace

    from gap_diagnosis.simulation.plant import cea_truth, plant_campaign
    from gap_diagnosis.validation.validate import run_trial, summarise

    plant_steps = [replace(s, disc_temperature_c=None) for s in steps]
    specs = [t.spec for t in v.trials if t.spec.kind == 'candidate'][: args.signal_trials]
    results = []
    for i, spec in enumerate(specs, 1):
        _say(args, f'  signal-level trial {i}/{len(specs)}: rendering {len(plant_steps)} steps and detecting')
        campaign = plant_campaign(
            plant_steps,
            seed=spec.seed,
            truth=cea_truth({spec.effect: spec.value}),
            level='signal',
            source=f'signal{spec.index}',
        )
        r, _ = run_trial(spec, plant_steps, solve, effects, config, campaign=campaign)
        results.append(r)
        _say(
            args,
            f'    true {spec.effect} = {spec.value:.4g} -> {r.top1} (oracle share {r.oracle_share:.2f}, '
            f'{r.elapsed_s:.1f} s)',
        )
    return summarise(results, effects)


def _revision() -> str:
    """Git revision of the CEA engine's code and model (with '+dirty' when they differ from it)."""
    import subprocess

    try:
        rev = subprocess.run(
            ['git', 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True, check=True, timeout=10
        ).stdout.strip()
        dirty = subprocess.run(
            ['git', 'status', '--porcelain', '--', 'src/cea_predictor/cea_predictor', 'config/cea'],
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return 'unknown'
    return rev + ('+dirty' if dirty.strip() else '')


def _say(args: argparse.Namespace, text: str) -> None:
    if not args.quiet:
        print(text, file=sys.stderr, flush=True)


def _progress(what: str, done: int, total: int) -> None:
    if done == 0:
        print(f'  {what}', file=sys.stderr, flush=True)
