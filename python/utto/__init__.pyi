from typing import Any, Sequence

import numpy as np
import numpy.typing as npt

__version__: str

class View:
    yaw: float
    scale: float
    flip_x: bool
    @property
    def matrix(self) -> npt.NDArray[np.float64]: ...
    @property
    def center(self) -> list[float]: ...

class RefineResult:
    @property
    def labels(self) -> npt.NDArray[np.int32]: ...
    @property
    def probs(self) -> npt.NDArray[np.float32]: ...
    @property
    def unary(self) -> npt.NDArray[np.float32]: ...
    @property
    def adapted_unary(self) -> npt.NDArray[np.float32]: ...
    @property
    def confidence(self) -> npt.NDArray[np.float32]: ...
    @property
    def reliability(self) -> npt.NDArray[np.float32]: ...
    @property
    def uncertainty(self) -> npt.NDArray[np.float32]: ...
    @property
    def solver(self) -> dict[str, Any]: ...
    @property
    def times(self) -> dict[str, float]: ...
    @property
    def converted_inputs(self) -> list[str]: ...

def refine(
    points: npt.ArrayLike,
    view_features: Sequence[npt.ArrayLike],
    text: npt.ArrayLike,
    normals: npt.ArrayLike | None = None,
    faces: npt.ArrayLike | None = None,
    phi: npt.ArrayLike | None = None,
    **options: Any,
) -> RefineResult: ...
def tta_plan(
    points: npt.ArrayLike, normals: npt.ArrayLike | None = None, views: int = 8, seed: int = 0
) -> list[dict[str, Any]]: ...
def encode_text(
    classes: Sequence[str], templates: str = "clip80", encoder: str = "builtin", prototypes: bool = False
) -> npt.NDArray[np.float32]: ...
def evaluate(
    pred: str, gt: str, labelset: str = "scannet20", convention: str = "scannet", max_dist: float = 0.05
) -> dict[str, Any]: ...
def segment(
    scene: str,
    out: str,
    classes: str = "scannet20",
    no_utto: bool = False,
    as_cloud: bool = False,
    backbone: str = "builtin",
    text_encoder: str = "builtin",
) -> str: ...
def fuse2d(
    scene: str,
    frames: str,
    out: str,
    pixel_labels: str = "",
    pixel_features: str = "",
    classes: str = "scannet20",
    trajectory: str = "",
    text_encoder: str = "builtin",
    border: int = 10,
    utto: bool = False,
) -> dict[str, Any]: ...
def ground(
    map: str, queries: Sequence[str], out: str, classes: str = "scannet20", text_encoder: str = "builtin"
) -> dict[str, Any]: ...
def reconstruct(input: str, out: str, gt: bool = False) -> str: ...
def read_ply(path: str) -> dict[str, Any]: ...
def write_ply(
    path: str,
    points: npt.ArrayLike,
    normals: npt.ArrayLike | None = None,
    faces: npt.ArrayLike | None = None,
    scalars: dict[str, npt.ArrayLike] = ...,
) -> None: ...
def read_npy(path: str) -> npt.NDArray[np.float32]: ...
def configure_heap() -> None: ...
