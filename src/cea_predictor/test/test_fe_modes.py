"""FE modal results as component input: Abaqus .dat eigenvalue output and Nastran .f06 real eigenvalues."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cea_predictor.ema_inputs import read_components
from cea_predictor.errors import CeaError
from cea_predictor.fe_modes import read_fe_frequencies

ABAQUS = """
 S T E P       1     C A L C U L A T I O N   O F   E I G E N V A L U E S

                              E I G E N V A L U E    O U T P U T

 MODE NO      EIGENVALUE              FREQUENCY         GENERALIZED MASS   COMPOSITE MODAL DAMPING
                             (RAD/TIME)   (CYCLES/TIME)

      1      -2.1037E-03      0.0000       0.0000          1.0000             0.0000
      2       5.4631E+08      23373.      3720.0          0.12300            0.0000
      3       1.2336E+09      35123.      5590.0          0.10100            0.0000
      4       2.3895E+09      48883.      7780.0          0.09800            0.0000

 THE ANALYSIS HAS BEEN COMPLETED
"""

NASTRAN = """
1    MSC NASTRAN JOB                                                          PAGE     12
                                              R E A L   E I G E N V A L U E S
   MODE    EXTRACTION      EIGENVALUE            RADIANS             CYCLES            GENERALIZED         GENERALIZED
    NO.       ORDER                                                                       MASS              STIFFNESS
        1         1        1.000000E-03        3.162278E-02        5.032921E-03        1.000000E+00        1.000000E-03
        2         2        1.330740E+08        1.153577E+04        1.836000E+03        1.000000E+00        1.330740E+08
        3         3        3.121646E+08        1.766818E+04        2.812000E+03        1.000000E+00        3.121646E+08
1    MSC NASTRAN JOB                                                          PAGE     13
"""


def test_abaqus_and_nastran_tables(tmp_path: Path) -> None:
    (tmp_path / 'pad.dat').write_text(ABAQUS)
    (tmp_path / 'caliper.f06').write_text(NASTRAN)
    np.testing.assert_allclose(read_fe_frequencies(tmp_path / 'pad.dat'), [3720.0, 5590.0, 7780.0])
    np.testing.assert_allclose(read_fe_frequencies(tmp_path / 'caliper.f06'), [1836.0, 2812.0])
    comps = read_components(tmp_path)
    assert sorted(comps) == ['caliper', 'pad']
    np.testing.assert_allclose(comps['pad'].frequencies_hz, [3720.0, 5590.0, 7780.0])


def test_fe_inputs_refused_with_reason(tmp_path: Path) -> None:
    (tmp_path / 'x.dat').write_text('no table here\n')
    with pytest.raises(CeaError, match=r'x\.dat: no EIGENVALUE OUTPUT table'):
        read_fe_frequencies(tmp_path / 'x.dat')
    (tmp_path / 'x.op2').write_bytes(b'\0\0')
    with pytest.raises(
        CeaError, match=r'x\.op2: Nastran \.op2 is not read: pyNastran releases .* require numpy < 2 .* give the \.f06'
    ):
        read_fe_frequencies(tmp_path / 'x.op2')
