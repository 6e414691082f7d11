"""`brake-bench sim ACTION`: the simulated bench's models (`sim effects`) and simulations (`sim campaign`).

Each action is a module with HELP, add_arguments(parser) and run(args) -> int, registered in ACTIONS
(name -> module); an action whose module is not installed is left out.
"""

from __future__ import annotations

import argparse
import json
import sys

HELP = 'Simulated bench: list the CEA effect models (effects), simulate a campaign (campaign)'

ACTIONS: dict[str, str] = {
    'effects': 'brake_bench.commands.sim',  # this module: EFFECTS_HELP / add_effects_arguments / run_effects
    'campaign': 'brake_bench.commands.sim_campaign',
}

EFFECTS_HELP = 'List the CEA engine effects (name, parameter, unit, range, default, candidate) as a table or JSON'


def add_effects_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `sim effects`."""
    parser.add_argument('--json', action='store_true', help='print JSON (a list of effect specs)')


def run_effects(args: argparse.Namespace) -> int:
    """Print the effects registry of cea_predictor.effects."""
    from cea_predictor.effects import EFFECTS

    specs = [spec.as_dict() for spec in EFFECTS.values()]
    if args.json:
        json.dump(specs, sys.stdout, indent=2)
        sys.stdout.write('\n')
        return 0
    print(f'{"effect":26s} {"parameter":38s} {"unit":6s} {"range":>18s} {"default":>8s}  candidate')
    for s in specs:
        rng = f'[{s["low"]:g}, {s["high"]:g}]'
        print(
            f'{s["name"]:26s} {s["parameter"]:38s} {s["unit"]:6s} {rng:>18s} {s["default"]:>8g}  '
            f'{"yes" if s["candidate"] else "no (control)"}'
        )
    return 0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Register the actions as sub-subcommands."""
    from brake_bench.cli import add_command_modules

    sub = parser.add_subparsers(dest='sim_action', metavar='ACTION', required=True)
    for name, module_name in ACTIONS.items():
        if module_name == __name__:
            cmd = sub.add_parser(name, help=EFFECTS_HELP, description=EFFECTS_HELP)
            add_effects_arguments(cmd)
            cmd.set_defaults(_sim_run=run_effects)
        else:
            add_command_modules(sub, {name: module_name}, '_sim_run')


def run(args: argparse.Namespace) -> int:
    """Run the chosen action."""
    return int(args._sim_run(args) or 0)
