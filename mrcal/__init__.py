"""mrcal: magnetic calibration and rotor run-up simulation of short MR squeeze-film dampers.

The chain: ``geometry`` (damper cross-section, mesh) -> ``fem`` (planar magnetostatics) ->
``mrcal`` (sweep, fit of B = I / (X1 + X2 h), comparison with the paper, command line, report)
-> ``dynamics`` (short MR squeeze-film damper force, rigid rotor run-up, Campbell diagram).
"""

__version__ = "0.1.0"
DISTRIBUTION = "mrcal-sfd"
