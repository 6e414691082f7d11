"""`brake-bench gap`: diagnose the sim-to-real gap of a measured campaign, or validate the method blind."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from brake_bench.batch import BatchOptions
    from brake_bench.progress import Progress
    from gap_diagnosis.diagnosis import DiagnosisConfig
    from gap_diagnosis.inputs import MeasuredCampaign
    from gap_diagnosis.prediction import EffectInfo, SolveFn
    from gap_diagnosis.simulation.campaign import MatrixStep
    from gap_diagnosis.simulation.controls import Control
    from gap_diagnosis.validation.kinds import KindResult, KindValidation
    from gap_diagnosis.validation.validate import TrialResult

HELP = 'Sim-to-real gap: diagnose a measured campaign against the CEA (diagnose), or validate the method blind.'

DEFAULT_VALIDATION_MATRIX = Path('config/gap/validation_matrix.yaml')
DEFAULT_SIGNAL_MATRIX = Path('config/gap/signal_matrix.yaml')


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
        'files, bags (analysed first), or campaign datasets (`analyze --dataset`; see --campaign, --date, --pad-set)',
    )
    d.add_argument('--out', type=Path, required=True, help='output directory')
    d.add_argument('--model', type=Path, default=None, help='brake model file (default config/brakes/thesis_lcv.yaml)')
    d.add_argument(
        '--cea-table',
        type=Path,
        default=None,
        help='baseline from this CEA table (cea sweep / cea import) instead of the engine: metrics and localisation',
    )
    _common(d)
    from brake_bench.batch import add_batch_arguments
    from brake_bench.dataset.options import add_filter_arguments

    add_filter_arguments(d)
    add_batch_arguments(d)
    v = sub.add_parser(
        'validate',
        help='blind validation on simulated campaigns: accuracy, false attributions',
        description='Simulate campaigns with a randomly drawn effect (withheld), diagnose, score.',
    )
    v.add_argument('--trials', type=int, default=60, help='number of trials (default: %(default)s)')
    v.add_argument('--seed', type=int, default=1, help='seed of the trial draw (default: %(default)s)')
    v.add_argument('--out', type=Path, required=True, help='output directory')
    v.add_argument('--model', type=Path, default=None, help='brake model file (default config/brakes/thesis_lcv.yaml)')
    v.add_argument(
        '--matrix',
        type=Path,
        default=DEFAULT_VALIDATION_MATRIX,
        help='campaign matrix of every trial (default: %(default)s)',
    )
    v.add_argument(
        '--signal-trials',
        type=int,
        default=0,
        help="also run this many candidate trials at signal level, with the truth file's controls: the "
        'simulated bench plant renders the microphone, the squeal detector finds the events (default: %(default)s)',
    )
    v.add_argument(
        '--independent-trials',
        type=int,
        default=0,
        help="also run this many candidate trials, with the truth file's controls, on the independent generator "
        '(gap_diagnosis.validation.independent: its own matrix, noise and tables) (default: %(default)s)',
    )
    v.add_argument(
        '--control-repeats',
        type=int,
        default=1,
        help='signal level: run each control of the truth file this many times (default: %(default)s)',
    )
    v.add_argument(
        '--signal-matrix',
        type=Path,
        default=DEFAULT_SIGNAL_MATRIX,
        help='campaign matrix of the signal-level trials (default: %(default)s)',
    )
    v.add_argument(
        '--truth',
        type=Path,
        default=None,
        help='truth file whose gap_controls the signal-level trials run (default: config/sim/truth.yaml)',
    )
    _common(v)
    from brake_bench.batch import add_batch_arguments

    add_batch_arguments(v)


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
    from brake_bench.batch import Batch, BatchOptions, batch_options
    from brake_bench.errors import BenchError
    from brake_bench.progress import Progress
    from gap_diagnosis.batch_solve import BatchSolve
    from gap_diagnosis.diagnosis import diagnose
    from gap_diagnosis.prediction import CachedSolver, engine_solver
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
    campaign = _measured_campaign(args, measured, config.tolerance_rel)
    _say(args, f'{len(campaign)} runs, {int(campaign.squeal().sum())} with squeal, {len(campaign.events)} events')
    solve: SolveFn
    effects: dict[str, EffectInfo]
    if args.cea_table is not None:
        from gap_diagnosis.prediction import TableSolve

        solve, effects = TableSolve(args.cea_table), {}
    else:
        solve, effects = engine_solver(args.model)
    names = config.candidates or [k for k, e in effects.items() if e.candidate]
    options = batch_options(args) if effects else BatchOptions(workers=1)  # a table answers without solves
    with (
        Progress('diagnose', len(names) * config.grid_size, 'fit', quiet=args.quiet) as bar,
        Batch(options) as batch,
    ):
        bar.say(f'CEA solves in {options.describe()}')
        solver = CachedSolver(
            solve,
            min_disc_participation=config.min_disc_participation,
            solve_many=None if options.in_process else BatchSolve(batch.map, batch.n_workers),
        )

        def progress(what: str, done: int, total: int) -> None:
            if done == 0:
                bar.say(f'  {what}')
                return
            if bar.done + 1 > bar.total:
                bar.set(bar.done, bar.done + total - done + 1)  # refinements and a second effect: more fits
            bar.advance()

        d = diagnose(campaign, solve, effects, config, progress=progress, solver=solver)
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


def _measured_campaign(args: argparse.Namespace, measured: list[Path], tolerance_rel: float) -> MeasuredCampaign:
    """The measured campaign: from analysis folders / events.csv files, or from campaign datasets (filtered)."""
    from brake_bench.dataset.reader import is_dataset
    from brake_bench.errors import BenchError
    from gap_diagnosis.inputs import build_campaign, read_campaign

    datasets = [p for p in measured if is_dataset(p)]
    if not datasets:
        return read_campaign(measured, tolerance_rel)
    if len(datasets) != len(measured):
        msg = '--measured: give campaign datasets or analysis folders, not both'
        raise BenchError(msg)
    from brake_bench.dataset.campaign import campaign_from_dataset

    filters: dict[str, Any] = {
        'campaign': _choice(args.campaign),
        'date': _dates(args.date),
        'pad_set': _choice(args.pad_set),
    }
    parts = [campaign_from_dataset(p, tolerance_rel, **filters) for p in datasets]
    if len(parts) == 1:
        return parts[0]
    whole = build_campaign([r for c in parts for r in c.runs], [e for c in parts for e in c.events], tolerance_rel)
    bands = [c.band_hz for c in parts if c.band_hz is not None]
    whole.band_hz = (max(b[0] for b in bands), min(b[1] for b in bands)) if bands else None
    return whole


def _choice(text: str | None) -> list[str] | None:
    return None if text is None else [x.strip() for x in text.split(',') if x.strip()]


def _dates(text: str | None) -> str | tuple[str, str] | None:
    """'YYYY-MM-DD' or 'FROM:TO' (inclusive)."""
    if text is None:
        return None
    first, sep, last = text.partition(':')
    return (first.strip(), last.strip()) if sep else text.strip()


def _validate(args: argparse.Namespace) -> int:
    import json

    from brake_bench.batch import Batch, batch_options
    from brake_bench.errors import BenchError
    from brake_bench.progress import Progress
    from gap_diagnosis.prediction import engine_solver
    from gap_diagnosis.simulation.campaign import load_matrix
    from gap_diagnosis.validation.report import write_validation
    from gap_diagnosis.validation.validate import validate

    if args.trials < 1:
        msg = f'--trials {args.trials} must be >= 1'
        raise BenchError(msg)
    if args.control_repeats < 0:
        msg = f'--control-repeats {args.control_repeats} must be >= 0'
        raise BenchError(msg)
    from gap_diagnosis.simulation.controls import load_controls

    controls = load_controls(args.truth) if args.signal_trials > 0 or args.independent_trials > 0 else {}
    signal_steps = load_matrix(args.signal_matrix) if args.signal_trials > 0 else []
    steps = load_matrix(args.matrix)
    solve, effects = engine_solver(args.model)
    n_runs = sum(s.repeats for s in steps)
    _say(args, f'{args.trials} blind trials of {n_runs} brake applications each ({args.matrix})')
    config = _config(args)
    options = batch_options(args).for_tasks(args.trials)
    with Progress('validate', args.trials, 'trial', quiet=args.quiet) as bar, Batch(options) as batch:
        bar.say(f'trials in {options.describe()}')

        def on_trial(r: TrialResult) -> None:
            bar.advance()
            mark = 'ok ' if r.correct else 'BAD'
            bar.say(
                f'  [{bar.done:3.0f}/{args.trials}] {mark} trial {r.spec.index}: true {r.spec.effect} = '
                f'{r.spec.value:.4g} -> {r.top1} (oracle share {r.oracle_share:.2f}, {r.elapsed_s:.1f} s)'
            )

        v = validate(
            args.trials,
            args.seed,
            steps,
            solve,
            effects,
            config,
            progress=on_trial,
            map_trials=None if options.in_process else batch.map,
        )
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
        from gap_diagnosis.validation.kinds import write_kind

        sv = _signal_trials(args, signal_steps, controls, solve, effects, config, options)
        smeta = {**meta, 'matrix': str(args.signal_matrix), 'level': 'signal'}
        sfiles = write_kind(sv, args.out / 'signal', smeta)
        print(json.dumps(sv.summary, indent=2))
        print(f'wrote {sfiles["json"]} and {sfiles["report"]}')
    if args.independent_trials > 0:
        from gap_diagnosis.validation.kinds import write_kind

        iv = _independent_trials(args, controls, solve, effects, config, options)
        imeta = {**meta, 'matrix': 'drawn by the generator', 'seed': args.seed + 1, 'level': 'independent generator'}
        ifiles = write_kind(iv, args.out / 'independent', imeta)
        print(json.dumps(iv.summary, indent=2))
        print(f'wrote {ifiles["json"]} and {ifiles["report"]}')
    return 0


def _signal_trials(
    args: argparse.Namespace,
    steps: list[MatrixStep],
    controls: dict[str, Control],
    solve: SolveFn,
    effects: dict[str, EffectInfo],
    config: DiagnosisConfig,
    options: BatchOptions,
) -> KindValidation:
    """Signal-level trials: drawn candidates and the truth file's controls, plant volts through the real detector."""
    import functools
    from dataclasses import replace

    from brake_bench.batch import Batch
    from brake_bench.progress import Progress
    from gap_diagnosis.validation.kinds import kind_specs, signal_trial, summarise_kind

    plant_steps = [replace(s, disc_temperature_c=None) for s in steps]
    specs = kind_specs(args.signal_trials, controls, args.control_repeats, args.seed, effects)
    task = functools.partial(signal_trial, steps=plant_steps, solve=solve, effects=effects, config=config)
    options = options.for_tasks(len(specs))
    with Progress('signal trials', len(specs), 'trial', quiet=args.quiet) as bar, Batch(options) as batch:
        bar.say(
            f'  {len(specs)} signal-level trials ({args.signal_trials} candidates, {len(controls)} controls x '
            f'{args.control_repeats}; rendering {len(plant_steps)} steps and detecting each)'
        )

        results = batch.map(task, specs, functools.partial(_kind_trial_ended, bar))
    return summarise_kind('signal level (plant acoustics, real detector)', results)


def _kind_trial_ended(bar: Progress, _index: int, r: KindResult) -> None:
    """One line per finished trial of a data kind, and the bar advanced."""
    bar.advance()
    bar.say(
        f'    trial {r.spec.index} {r.spec.name} {r.spec.physics} -> {r.top1} ({r.answer_class}) '
        f'{"ok" if r.correct else "BAD"} (oracle share {r.oracle_share:.2f}, {r.elapsed_s:.1f} s)'
    )


def _independent_trials(
    args: argparse.Namespace,
    controls: dict[str, Control],
    solve: SolveFn,
    effects: dict[str, EffectInfo],
    config: DiagnosisConfig,
    options: BatchOptions,
) -> KindValidation:
    """Trials on the independent generator: drawn candidates and the truth file's controls, read as measured."""
    import functools

    from brake_bench.batch import Batch
    from brake_bench.progress import Progress
    from gap_diagnosis.validation.kinds import independent_trial, kind_specs, summarise_kind

    specs = kind_specs(args.independent_trials, controls, args.control_repeats, args.seed + 1, effects)
    task = functools.partial(independent_trial, solve=solve, effects=effects, config=config)
    options = options.for_tasks(len(specs))
    with Progress('independent trials', len(specs), 'trial', quiet=args.quiet) as bar, Batch(options) as batch:
        results = batch.map(task, specs, functools.partial(_kind_trial_ended, bar))
    return summarise_kind('independent generator', results)


def _revision() -> str:
    """Git revision of the CEA engine's code and model (with '+dirty' when they differ from it)."""
    import subprocess

    try:
        rev = subprocess.run(
            ['git', 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True, check=True, timeout=10
        ).stdout.strip()
        dirty = subprocess.run(
            ['git', 'status', '--porcelain', '--', 'src/cea_predictor/cea_predictor', 'config/cea', 'config/brakes'],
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
