"""Brake bench: controller, recorder, bring-up, command line and reports."""
