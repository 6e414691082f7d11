"""Errors of the squeal_detector package."""

from __future__ import annotations


class DetectorError(Exception):
    """A detector error whose message names the field, file or value at fault."""
