"""Print the compile flags that match an installed YADE, derived from its yade.config.

Run with any Python 3: it reads <libDir>/py/yade/config.py as text and executes it in a private
namespace (it only sets variables), so YADE itself is not booted.

Output (one item per line, for CMake): "VERSION <v>", "DEFINE <-Dx>", "FLAG <-fy>", "BITS <n>".
A feature not in FEATURE_FLAGS stops the build: an unknown feature may change class layouts,
and a silently wrong layout corrupts memory instead of failing.
"""
import os
import sys

# feature name in yade.config.features -> compiler arguments it implies in YADE's own CMake build
FEATURE_FLAGS = {
    "LOGGER": ["-DYADE_BOOST_LOG", "-DBOOST_LOG_DYN_LINK", "-DMAX_LOG_LEVEL=5"],
    "USEFUL_ERRORS": [],
    "COMPLEX_MP": ["-DYADE_COMPLEX_MP"],
    "VTK": ["-DYADE_VTK"],
    "OPENMP": ["-DYADE_OPENMP", "-fopenmp"],
    "GTS": ["-DYADE_GTS"],
    "QT5": ["-DYADE_OPENGL", "-DYADE_QT5", "-DQT_NO_KEYWORDS"],
    "CGAL": ["-DYADE_CGAL", "-DCGAL_DISABLE_ROUNDING_MATH_CHECK", "-frounding-math"],
    "PFVFLOW": ["-DFLOW_ENGINE"],
    "LINSOLV": ["-DLINSOLV"],
    "MPI": ["-DYADE_MPI"],
    "TWOPHASEFLOW": ["-DTWOPHASEFLOW"],
    "LS_DEM": ["-DYADE_LS_DEM"],
    "FEMLIKE": ["-DYADE_FEM"],
    "GL2PS": ["-DYADE_GL2PS"],
    "LBMFLOW": ["-DLBM_ENGINE"],
    "THERMAL": ["-DTHERMAL"],
    "PARTIALSAT": ["-DPARTIALSAT"],
    "POTENTIAL_PARTICLES": ["-DYADE_POTENTIAL_PARTICLES"],
    "POTENTIAL_BLOCKS": ["-DYADE_POTENTIAL_BLOCKS"],
    "SPH": ["-DYADE_SPH"],                   # adds members to State
    "DEFORM": ["-DYADE_DEFORM"],             # adds a member to State
    "LIQMIGRATION": ["-DYADE_LIQMIGRATION"], # adds members to State
    "MASK_ARBITRARY": ["-DYADE_MASK_ARBITRARY", "-DYADE_MASK_ARBITRARY_SIZE=256"],
    "VECTORIZE": [],
}

# YADE's build also adds flags when a feature is ABSENT. Without VECTORIZE it disables Eigen's
# alignment, which changes the size of Quaternionr and so every offset in State after se3: the ABI
# test (tests/yade, test_abi_*) reads State.vel wrongly when this is missed.
ABSENT_FEATURE_FLAGS = {
    "VECTORIZE": ["-DEIGEN_DONT_VECTORIZE", "-DEIGEN_DONT_ALIGN", "-DEIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT"],
}


def main(lib_dir):
    path = os.path.join(lib_dir, "py", "yade", "config.py")
    if not os.path.exists(path):
        sys.exit("yade_features.py: no YADE config at %s (is YADE installed?)" % path)
    os.environ.setdefault("HOME", "/tmp")
    ns = {"__file__": path}
    with open(path) as f:
        exec(compile(f.read(), path, "exec"), ns)
    features = list(dict.fromkeys(ns["features"]))  # the package lists PFVFLOW twice
    unknown = [f for f in features if f not in FEATURE_FLAGS]
    if unknown:
        sys.exit("yade_features.py: YADE feature(s) %s have no known compile flags; add them to FEATURE_FLAGS"
                 % ", ".join(unknown))
    bits, dec = int(ns["highPrecisionBits"]), int(ns["highPrecisionDecimalPlaces"])
    out = ["VERSION " + ns["version"], "BITS %d" % bits,
           "DEFINE -DYADE_REAL_BIT=%d" % bits, "DEFINE -DYADE_REAL_DEC=%d" % dec, "DEFINE -DYADE_ODEINT"]
    implied = [arg for feat in features for arg in FEATURE_FLAGS[feat]]
    implied += [arg for feat, args in ABSENT_FEATURE_FLAGS.items() if feat not in features for arg in args]
    for arg in implied:
        out.append(("DEFINE " if arg.startswith("-D") else "FLAG ") + arg)
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/usr/lib/x86_64-linux-gnu/yade-double")
