"""CEA predictor: reduced-order complex eigenvalue analysis, CEA tables, the predictor node, gap diagnosis."""

import os

# The engine solves many small (~60 x 60) eigenproblems: multi-threaded BLAS only adds overhead there (measured
# 10x slower matrix products on the 2-core bench PC). Takes effect when cea_predictor is imported before numpy.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
