"""CEA predictor: reduced-order complex eigenvalue analysis, CEA tables, gap diagnosis."""
