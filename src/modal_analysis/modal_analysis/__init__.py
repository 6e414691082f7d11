"""Experimental modal analysis of impact-hammer tests: readers, FRF estimation, poles, mode shapes and MAC."""
