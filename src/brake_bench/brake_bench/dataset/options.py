"""The command-line options that point `brake-bench analyze` and `gap diagnose` at a campaign dataset."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_dataset_arguments(parser: argparse.ArgumentParser) -> None:
    """--dataset DIR and where the analysed recordings belong in it (campaign, date, pad set)."""
    parser.add_argument(
        '--dataset',
        type=Path,
        default=None,
        metavar='DIR',
        help='append the analysis to this campaign dataset (Parquet); recordings already in it with the same '
        'settings are skipped',
    )
    parser.add_argument(
        '--campaign',
        default=None,
        metavar='NAME',
        help="campaign partition (default: the recording's test matrix name, else 'unnamed')",
    )
    parser.add_argument(
        '--date',
        default=None,
        metavar='YYYY-MM-DD',
        help="date partition (default: the recording's start date, UTC, else its file's modification date)",
    )
    parser.add_argument('--pad-set', default='A', metavar='SET', help='pad set tested (default: %(default)s)')


def add_filter_arguments(parser: argparse.ArgumentParser) -> None:
    """Filters on a dataset's rows: campaign, date (or a range) and pad set."""
    parser.add_argument('--campaign', default=None, metavar='NAME[,NAME]', help='only these campaigns')
    parser.add_argument(
        '--date', default=None, metavar='DATE|FROM:TO', help='only this date, or dates FROM:TO inclusive (YYYY-MM-DD)'
    )
    parser.add_argument('--pad-set', default=None, metavar='SET[,SET]', help='only these pad sets')
