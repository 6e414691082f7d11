"""Errors of the sim-to-real gap diagnosis."""

from cea_predictor.errors import CeaError


class GapError(CeaError):
    """A gap-diagnosis error whose message names the file, field or value at fault."""
