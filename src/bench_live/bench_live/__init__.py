"""Live view of the bench: a read-only Foxglove bridge and the terminal monitor's screen.

Both are built over one view model of the bench's topics (rolling spectrogram, levels, CEA beside the tones).
"""
