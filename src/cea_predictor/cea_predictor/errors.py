"""Errors of the cea_predictor package."""


class CeaError(Exception):
    """A CEA-level error whose message names the field, file or value at fault."""
