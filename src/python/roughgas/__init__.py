"""roughgas: kinetic theory of granular gases of inelastic rough hard spheres.

An impurity (species 1) in a host (species 2) homogeneous cooling state: the Maxwellian and
Sonine theories, DSMC and event-driven MD, as the `roughgas` command line has them. Every
function takes the CLI's flags as keywords (`size_ratio=2.0` is `--size-ratio 2`), with the
CLI's defaults and ranges, and returns the CLI's JSON as dicts and its CSV columns as numpy
arrays (the same floats, bit for bit):

    hcs(**physics)            the theory's HCS, every root classified (hcs --json)
    sweep(vary=, start=, stop=, points=, **physics)   the theory along a parameter (arrays)
    dsmc(**settings)          DSMC, estimates with error bars, verdicts, series (arrays)
    md(**settings)            event-driven MD, likewise
    mimic(**physics)          the mass ratio at which species 1 has the host's temperatures
    load_scene(path)          a scene file as a dict; pass it back as scene=

Bad input raises ValueError naming the keyword and its allowed range; an unknown or missing
keyword raises TypeError naming it, as Python's own calls do. Long runs release the
GIL and stop on Ctrl-C with KeyboardInterrupt carrying the result so far as `.partial`.
"""

from ._core import __version__, dsmc, hcs, load_scene, md, mimic, sweep

__all__ = ["hcs", "sweep", "dsmc", "md", "mimic", "load_scene", "__version__"]
