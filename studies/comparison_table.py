"""The shear comparison's summary as Markdown tables (docs/shear-box.md and, brief, README.md), from summary.csv.

Run:  python3.11 studies/comparison_table.py [--brief | --packings] [SUMMARY_CSV]   (default: the committed results)
(--brief: the README's short table, the steady-state window only; without it, the full table of docs/shear-box.md)
One row per (N, inertial number, window): the periodic cell's stress ratio, and each set-up's difference
from the cell in per cent, +- one standard error across the seeds; for the weak box with contacts also
solid fraction, dilatancy, disks lost (each run's largest number at any frame of the whole run, averaged
over the seeds) and the left/right difference of the mean flow per height (RMS over 10 bins, over V), and for the
never re-cut box its disks lost. A group missing from a window broke down before its end (see the window's
comparison.txt). --packings: the packings of the study's own making (summary rows with `packing` set) against the
compacted periodic cell. The tables are dem.tables' brief_comparison, comparison_table and packing_table.
"""
import sys

from dem import cli, tables


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('summary', nargs='?', default=tables.COMPARISON_SUMMARY, metavar='SUMMARY_CSV',
                    help="the shear comparison's summary.csv (default: the committed studies/results/shear-comparison/)")
    which = ap.add_mutually_exclusive_group()
    which.add_argument('--brief', action='store_true', help="the README's short table: the steady-state window only")
    which.add_argument('--packings', action='store_true', help="the packings of the study's own making against the cell")
    return ap


def main(argv=None):
    """Prints the table the command line `argv` asks for and returns its text."""
    a = parser().parse_args(argv)
    make = tables.brief_comparison if a.brief else tables.packing_table if a.packings else tables.comparison_table
    text = make(a.summary)
    sys.stdout.write(text)
    return text


if __name__ == '__main__':
    main()
