"""Two packings of the study's own making that do not come from the periodic compaction, for shearing them
through run_shear_box.py's packing=FILE.csv: disks poured under gravity into a box that is periodic in x
(YADE's periodic cell: no side walls, so the settled packing repeats with the cell width, and the box then
takes the period at which the images of its sides touch) onto a rigid floor of fixed disks, settled; 25 % more
disks than N are poured and the N lowest kept, since the poured free surface is too rough for the box's driven
layer (dem.packing.check_packing refuses it).

Run:  scripts/yade-ext -n -x studies/make_packings.py OUT_DIR [--quick]
      (--quick: 60 disks in a box 8 mean diameters wide, for the tests)
Writes OUT_DIR/gravity-settled.csv (radii uniform in 1 mm +- 30 %) and OUT_DIR/bidisperse.csv (a 50/50 mix of
radii 0.7 mm and 1.4 mm), columns x, y, r [m] (centres wrapped into the cell, the floor excluded), with
'#' comment lines saying how each was made; each is checked with dem.packing.read_packing (the box's
refusals) and its solid fraction printed. Units SI. The making is dem.make_packings (YADE); this is its command line,
whose --help needs no YADE.
"""
from dem import cli


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('out', metavar='OUT_DIR', help='folder the packings are written to (created)')
    ap.add_argument('--quick', action='store_true', help='60 disks in a box 8 mean diameters wide, for the tests')
    return ap


def main(argv=None):
    """make_packings.py OUT_DIR [--quick] (argv without the script's name; default sys.argv[1:])."""
    a = parser().parse_args(argv)
    from dem import make_packings  # imports YADE: after the command line, so that --help runs without it
    make_packings.make(a.out, quick=a.quick)


if __name__ == '__main__':
    main()
