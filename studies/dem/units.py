"""Units caught before a shear run starts: a mean radius or a pressure that is probably in other units is refused
(UnitsError, a ValueError whose message is one line naming the parameter, its value, the unit expected and the
override), so that a run given millimetres as metres or kilopascals as pascals stops within seconds instead of
running to the end (a box kilometres wide) or for minutes in a compaction that cannot settle. Pure Python (no YADE).

check_shear_parameters(P) checks the parameters of studies/run_shear_box.py (its read_parameters' yade.params.table
`P`); check_packing_radii(path) the radii of a packing of one's own (packing=FILE.csv, dem.packing.read_packing:
columns x, y, r in metres). `unitsChecked=0` in P turns both off: the user says the units are as meant.

The bands, and why:
  mean radius   MEAN_RADIUS_BAND, 10 um to 0.1 m. The committed studies' disks are 1 mm (dem.shear_run's compaction
                radius, radii uniform in 1 mm * (1 +- polydispersity)) or 0.7 and 1.4 mm (the committed packings);
                1 mm disks given in millimetres as metres have a mean radius of 1 m, in micrometres of 1000 m.
  pressure      PRESSURE_OVER_YOUNG_BAND: pressure / young in [1e-4, 1e-2] (2D). With the contact law the box uses
                (Ip2_FrictMat_FrictMat_FrictPhys: normal stiffness kn = young * R for two disks of radius R) and the
                stress over the thickness t = 2 R, a 2D packing of coordination Z and solid fraction phi under a
                pressure p carries a mean contact force f = pi p d^2 / (Z phi), hence a mean overlap
                delta / d = 2 pi p / (Z phi young), about 2 p / young (Z about 4, phi 0.84); the ratio does not depend
                on the radius. The committed studies all run at young 1e8 Pa and pressure 1e5 Pa, p / young = 1e-3
                (overlaps about 0.2 % of a diameter), the middle of the band in decades. Above 1e-2 the disks are no
                longer nearly rigid: measured at 200 disks, the compacted solid fraction is 0.830, 0.845 and 0.885 at
                p / young = 1e-4, 1e-3 and 1e-2, so the overlaps themselves add about 4 % at 1e-2 (a young given in
                MPa, 100, makes the ratio 1e3). Below 1e-4 the preparation does not finish: the compaction's and the
                consolidation's servo rates scale with p / young (dem.packing.compact_periodic,
                dem.shear_box.consolidate), and measured at 200 disks the compaction settles in 18 961 steps at
                1e-3 and 116 101 steps at 1e-4, but does not settle in its 400 000 steps at 3e-5 or 1e-5 (8 to 14 s,
                then 'compaction did not settle'), and a pressure given in kPa as Pa (100) makes it 1e-6.
  density       not checked: at a fixed inertial number it sets only the time scale (the time step grows as
                sqrt(density), the shear rate falls as 1 / sqrt(density)), so the steps and every dimensionless result
                are the same in kg/m3 or g/cm3.
"""
import csv
import math

MEAN_RADIUS_BAND = (1e-5, 0.1)            # [m]
PRESSURE_OVER_YOUNG_BAND = (1e-4, 1e-2)   # [-] pressure [Pa] / young [Pa], 2D (stress over the thickness 2 R)
DEFAULT_MEAN_RADIUS = 1e-3                # [m] the compacted packing's mean radius (dem.shear_run)
OVERRIDE = 'unitsChecked=0'               # the parameter that turns the checks off


class UnitsError(ValueError):
    """A parameter probably in other units: `parameter` (its name), `value`, `unit` (the unit expected); the message
    is one line naming them and the override (OVERRIDE)."""

    def __init__(self, parameter, value, unit, message):
        super().__init__(message)
        self.parameter, self.value, self.unit = parameter, value, unit


def check_mean_radius(mean_radius, source='the disks', parameter='radius'):
    """Refuses (UnitsError naming `parameter`) a mean radius [m] outside MEAN_RADIUS_BAND; `source` names the disks in
    the message (a packing file, say)."""
    lo, hi = MEAN_RADIUS_BAND
    if not lo <= mean_radius <= hi:
        raise UnitsError(parameter, mean_radius, 'm', '%s: the mean radius is %g m, outside %g m to %g m: radii are in '
                         'metres (1 mm is 0.001; millimetres or micrometres given as metres?); if meant, add %s'
                         % (source, mean_radius, lo, hi, OVERRIDE))


def check_pressure(pressure, young):
    """Refuses (UnitsError, parameter 'pressure') a pressure [Pa] whose ratio to the disks' young [Pa] is outside
    PRESSURE_OVER_YOUNG_BAND (see the module docstring for why)."""
    lo, hi = PRESSURE_OVER_YOUNG_BAND
    ratio = pressure / young
    if not lo <= ratio <= hi:
        raise UnitsError('pressure', pressure, 'Pa', 'pressure=%g Pa is %.3g of young=%g Pa, outside %g to %g, the band '
                         'of pressure / young in which the disks stay nearly rigid and the packing settles: both are in Pa '
                         '(100 kPa is pressure=1e5, 100 MPa is young=1e8); if meant, add %s'
                         % (pressure, ratio, young, lo, hi, OVERRIDE))


def packing_radii(path):
    """The radii [m] in column r of a packing CSV (lines starting with # are comments), or None when the file cannot
    be read, has no column r, or a radius that is not a finite positive number: dem.packing.read_packing then names
    the problem."""
    try:
        with open(path, newline='') as f:
            rows = csv.DictReader(line for line in f if line.strip() and not line.lstrip().startswith('#'))
            radii = [float(row['r']) for row in rows]
    except (OSError, KeyError, TypeError, ValueError, csv.Error, UnicodeDecodeError):
        return None
    if not radii or not all(math.isfinite(r) and r > 0 for r in radii):
        return None
    return radii


def check_packing_radii(path):
    """Refuses (UnitsError, parameter 'packing') a packing CSV (packing=FILE.csv) whose mean radius is outside
    MEAN_RADIUS_BAND. A file that cannot be read as a packing passes: dem.packing.read_packing refuses it, naming the
    problem. Returns the mean radius [m], or None."""
    radii = packing_radii(path)
    if radii is None:
        return None
    mean = sum(radii) / len(radii)
    check_mean_radius(mean, 'packing %s' % path, parameter='packing')
    return mean


def check_shear_parameters(P):
    """Refuses (UnitsError) a shear run's parameters (studies/run_shear_box.py's yade.params.table: packing, young
    [Pa], pressure [Pa]) that are probably in other units: the mean radius (the packing's, or DEFAULT_MEAN_RADIUS)
    outside MEAN_RADIUS_BAND, or pressure / young outside PRESSURE_OVER_YOUNG_BAND. Nothing is checked when
    P.unitsChecked is 0. Call it after the checks that pressure and young are > 0."""
    if not getattr(P, 'unitsChecked', 1):
        return
    if getattr(P, 'packing', ''):
        check_packing_radii(P.packing)
    else:
        check_mean_radius(DEFAULT_MEAN_RADIUS)
    check_pressure(P.pressure, P.young)
