# Type stubs of the photonmap module (python/*.cpp); docs/python.md. The render options are
# the command line's (render/render_options.h); python/tests/test_stubs.py checks that this
# file lists each of them.
import os
from types import SimpleNamespace
from typing import Any, Callable, Literal, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

Path = Union[str, os.PathLike[str]]
FloatArray = npt.NDArray[np.floating[Any]]
Image = npt.NDArray[np.float32]

class Error(RuntimeError): ...
class SceneError(Error): ...

class Scene:
    path: str
    warnings: list[str]
    width: int
    height: int

class RenderResult:
    image: Image
    stats: dict[str, Any]

class PhotonMap:
    name: str
    positions: npt.NDArray[np.float32]
    powers: npt.NDArray[np.float32]
    directions: npt.NDArray[np.float32]
    normals: npt.NDArray[np.float32]
    depths: npt.NDArray[np.uint8]
    def __len__(self) -> int: ...
    def estimate(self, points: FloatArray, normals: FloatArray, *, k: Optional[int] = None,
                 max_radius: Optional[float] = None,
                 filter: Optional[Literal["box", "cone", "gaussian"]] = None,
                 max_plane_distance: Optional[float] = None) -> npt.NDArray[np.float32]: ...
    def nearest(self, points: FloatArray, k: int, *, max_radius: float = ...
                ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float32]]: ...

def load(source: Union[Path, Mapping[str, Any], None] = None, *, strict: bool = False) -> Scene: ...

def render(
    scene: Scene,
    *,
    progress: Union[None, bool, Callable[[int, Optional[int]], object]] = None,
    width: Optional[int] = None,
    height: Optional[int] = None,
    spp: Optional[int] = None,
    photons: Optional[int] = None,
    caustic_photons: Optional[int] = None,
    k: Optional[int] = None,
    max_radius: Optional[float] = None,
    gather_rays: Optional[int] = None,
    gather_bounces: Optional[int] = None,
    max_depth: Optional[int] = None,
    integrator: Optional[Literal["photonmap", "path", "light", "sppm"]] = None,
    mode: Optional[Literal["full", "photons"]] = None,
    no_projection_maps: Optional[bool] = None,
    caustic_k: Optional[int] = None,
    caustic_max_radius: Optional[float] = None,
    caustic_filter: Optional[Literal["box", "cone", "gaussian"]] = None,
    filter: Optional[Literal["box", "triangle", "gaussian", "mitchell", "sinc", "lanczos"]] = None,
    no_disc_coverage: Optional[bool] = None,
    no_precompute: Optional[bool] = None,
    gather_importance: Optional[bool] = None,
    guide_emission: Optional[bool] = None,
    no_guide_emission: Optional[bool] = None,
    volume_estimate: Optional[Literal["beam", "collision"]] = None,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
    exposure: Optional[float] = None,
    max_memory: Optional[int] = None,
    passes: Optional[int] = None,
    time: Optional[float] = None,
    photons_per_pass: Optional[int] = None,
    initial_radius: Optional[float] = None,
    alpha: Optional[float] = None,
) -> RenderResult: ...

def trace_photons(
    scene: Scene,
    *,
    width: Optional[int] = None,
    height: Optional[int] = None,
    spp: Optional[int] = None,
    photons: Optional[int] = None,
    caustic_photons: Optional[int] = None,
    k: Optional[int] = None,
    max_radius: Optional[float] = None,
    gather_rays: Optional[int] = None,
    gather_bounces: Optional[int] = None,
    max_depth: Optional[int] = None,
    integrator: Optional[Literal["photonmap", "path", "light", "sppm"]] = None,
    mode: Optional[Literal["full", "photons"]] = None,
    no_projection_maps: Optional[bool] = None,
    caustic_k: Optional[int] = None,
    caustic_max_radius: Optional[float] = None,
    caustic_filter: Optional[Literal["box", "cone", "gaussian"]] = None,
    filter: Optional[Literal["box", "triangle", "gaussian", "mitchell", "sinc", "lanczos"]] = None,
    no_disc_coverage: Optional[bool] = None,
    no_precompute: Optional[bool] = None,
    gather_importance: Optional[bool] = None,
    guide_emission: Optional[bool] = None,
    no_guide_emission: Optional[bool] = None,
    volume_estimate: Optional[Literal["beam", "collision"]] = None,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
    exposure: Optional[float] = None,
    max_memory: Optional[int] = None,
    passes: Optional[int] = None,
    time: Optional[float] = None,
    photons_per_pass: Optional[int] = None,
    initial_radius: Optional[float] = None,
    alpha: Optional[float] = None,
) -> SimpleNamespace:
    """global_map, caustic_map, volume_map (PhotonMap) and stats (dict)."""

def options() -> list[dict[str, Any]]: ...
def read(path: Path) -> Image: ...
def write(path: Path, image: FloatArray, *, exposure: float = 0.0) -> None: ...
def compare(a: Union[Path, FloatArray], b: Union[Path, FloatArray], *, clamp: float = 1.0
            ) -> dict[str, Any]: ...
