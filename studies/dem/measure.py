"""Measurements in the sheared layer that need no YADE: the material's frame and the solid fraction of a band.

Lengths [m]; pure numpy.
"""
import numpy as np


def material_frame(x, y, dmean, xc):
    """x shifted at each height so that the material's centre line lies at xc [m]. The weak-periodic box's
    material is no parallelogram once a shear band forms: each height has moved by its own integrated
    displacement, and only this frame maps it back onto a rectangle of the period's width. The centre
    line runs, piecewise linear in height, through the median x of each band one mean diameter high with
    at least 3 disks (and flat beyond the first and last such band)."""
    bands = np.floor(y / dmean).astype(int)
    yc, xm = [], []
    for k in np.unique(bands):
        sel = bands == k
        if sel.sum() >= 3:
            yc.append(np.median(y[sel]))
            xm.append(np.median(x[sel]))
    if not yc:
        return x - (np.median(x) - xc)
    order = np.argsort(yc)
    return x - (np.interp(y, np.array(yc)[order], np.array(xm)[order]) - xc)

def band_solid_fraction(y, r, y0, y1, width, samples=200):
    """Solid fraction of the height band [y0, y1] of a layer of horizontal width `width` [m] (the period,
    the cell width or the wall gap): the covered length of each of `samples` horizontal lines, the sum
    of the chords of the disks (heights y, radii r) it crosses, over the width, averaged over the lines
    [-]. Exact for any shape the material takes within its width (a sheared cell, a shear band)."""
    lines = np.linspace(y0, y1, samples)[:, None]
    h2 = r[None, :] ** 2 - (lines - y[None, :]) ** 2
    return float(np.mean(np.sum(2 * np.sqrt(np.clip(h2, 0, None)), axis=1)) / width)
