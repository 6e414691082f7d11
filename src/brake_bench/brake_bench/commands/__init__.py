"""Subcommands of the brake-bench command line, one module each."""
