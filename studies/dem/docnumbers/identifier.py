"""docs/identifier.md's numbers: how often the shear box identifies its boundary, per unit strain, identified every
100 steps and on deformation (the speed-accuracy study's settings weak-default and weak-neighbourFraction0.1)."""
from .benchmarks import FIXED, ON_DEFORMATION, identifications

NUMBERS = {
    'id.identificationsFixed': lambda: '%.0f' % identifications(FIXED),
    'id.identificationsMoved': lambda: '%.0f' % identifications(ON_DEFORMATION),
}
