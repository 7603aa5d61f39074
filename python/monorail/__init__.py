"""monorail: straddle-type monorail trains on flexible track beams, with a Rust core.

The package is being built issue by issue; today it offers the track-beam model
(:mod:`monorail.beam`) and its verification against closed-form solutions
(:mod:`monorail.verification`). SI units everywhere.
"""

from monorail import beam, verification
from monorail._native import SimulationError, __version__

__all__ = ["SimulationError", "__version__", "beam", "verification"]
