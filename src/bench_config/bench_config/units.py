"""Units and physical constants shared by the packages (SI inside, bar/rpm/degC at the bench's edges)."""

PA_PER_BAR = 1.0e5
"""Pascal per bar."""

REFERENCE_SOUND_PRESSURE_PA = 20.0e-6
"""Reference pressure of the sound pressure level, re 20 uPa."""
