# Type stubs of the roughgas module (src/python/: the functions' docstrings say more).
# Keywords are the CLI's flags with `_` for `-`; None (or leaving a keyword out) means the
# CLI's default. Physics keywords, taken by every function:
#   alpha, beta, kappa, alpha22, beta22, alpha12, beta12, kappa1, kappa2, mass_ratio,
#   size_ratio, dimension, concentration, alpha11, beta11, scene
import os
from typing import Any, Dict, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Scene = Union[str, "os.PathLike[str]", Dict[str, Any]]
Theory = Literal["maxwellian", "sonine"]
Level = Literal["linear", "quadratic"]
Vary = Literal[
    "alpha", "beta", "kappa", "alpha22", "beta22", "alpha12", "beta12", "kappa1", "kappa2",
    "mass_ratio", "size_ratio", "concentration",
]

def hcs(
    *,
    alpha: Optional[float] = None,
    beta: Optional[float] = None,
    kappa: Optional[float] = None,
    alpha22: Optional[float] = None,
    beta22: Optional[float] = None,
    alpha12: Optional[float] = None,
    beta12: Optional[float] = None,
    kappa1: Optional[float] = None,
    kappa2: Optional[float] = None,
    mass_ratio: Optional[float] = None,
    size_ratio: Optional[float] = None,
    dimension: Optional[int] = None,
    concentration: Optional[float] = None,
    alpha11: Optional[float] = None,
    beta11: Optional[float] = None,
    theory: Optional[Union[Theory, Literal["galerkin"]]] = None,
    sonine_level: Optional[Level] = None,
    galerkin_spin_nodes: Optional[int] = None,
    galerkin_laguerre: Optional[int] = None,
    galerkin_decades: Optional[float] = None,
    galerkin_orientation: Optional[int] = None,  # E: 1 (default, galerkin.md §17) or 0
    scene: Optional[Scene] = None,
) -> Dict[str, Any]: ...

def sweep(
    *,
    vary: Vary,
    start: float,
    stop: float,
    points: int = 101,
    log: bool = False,
    mass_law: Optional[Literal["equal_density"]] = None,
    theory: Optional[Union[Theory, Literal["galerkin"]]] = None,
    sonine_level: Optional[Level] = None,
    galerkin_spin_nodes: Optional[int] = None,
    galerkin_laguerre: Optional[int] = None,
    galerkin_decades: Optional[float] = None,
    galerkin_orientation: Optional[int] = None,  # E: 1 (default, galerkin.md §17) or 0
    force: bool = False,
    alpha: Optional[float] = None,
    beta: Optional[float] = None,
    kappa: Optional[float] = None,
    alpha22: Optional[float] = None,
    beta22: Optional[float] = None,
    alpha12: Optional[float] = None,
    beta12: Optional[float] = None,
    kappa1: Optional[float] = None,
    kappa2: Optional[float] = None,
    mass_ratio: Optional[float] = None,
    size_ratio: Optional[float] = None,
    dimension: Optional[int] = None,
    concentration: Optional[float] = None,
    alpha11: Optional[float] = None,
    beta11: Optional[float] = None,
    scene: Optional[Scene] = None,
) -> Dict[str, npt.NDArray[Any]]: ...

def dsmc(
    *,
    hosts: Optional[int] = None,
    impurities: Optional[int] = None,
    collisions_per_particle: Optional[float] = None,
    replicas: Optional[int] = None,
    seed: Optional[int] = None,
    sample_interval: Optional[float] = None,
    selection: Optional[Literal["ntc", "classes", "sphere"]] = None,
    initial: Union[None, Literal["theory"], Tuple[float, float, float]] = None,
    until_stationary: bool = False,
    target_stderr: Optional[float] = None,
    size_ratios: Optional[Sequence[float]] = None,
    mass_law: Optional[Literal["equal_density"]] = None,
    particles: Optional[int] = None,
    distributions: bool = False,
    quiet: bool = False,
    checkpoint: Optional[Union[str, "os.PathLike[str]"]] = None,
    every: Optional[float] = None,
    resume: Optional[Union[str, "os.PathLike[str]"]] = None,
    **physics: Any,
) -> Dict[str, Any]: ...

def md(
    *,
    hosts: Optional[int] = None,
    impurities: Optional[int] = None,
    packing: Optional[float] = None,
    collisions_per_particle: Optional[float] = None,
    seed: Optional[int] = None,
    replicas: Optional[int] = None,
    impurity_mode: Optional[Literal["tracer", "mixture"]] = None,
    no_impurity_collisions: bool = False,
    until_stationary: bool = False,
    target_stderr: Optional[float] = None,
    initial: Optional[Literal["equal", "theory"]] = None,
    sample_interval: Optional[float] = None,
    cell_factor: Optional[float] = None,
    distributions: bool = False,
    quiet: bool = False,
    checkpoint: Optional[Union[str, "os.PathLike[str]"]] = None,
    every: Optional[float] = None,
    resume: Optional[Union[str, "os.PathLike[str]"]] = None,
    **physics: Any,
) -> Dict[str, Any]: ...

def mimic(
    *,
    start: Optional[float] = None,
    stop: Optional[float] = None,
    points: int = 21,
    log: bool = False,
    **physics: Any,
) -> Dict[str, Any]: ...

def load_scene(
    path: Optional[Union[str, "os.PathLike[str]"]] = None, **physics: Any
) -> Dict[str, Any]: ...
