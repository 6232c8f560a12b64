"""utto: depth-only open-vocabulary 3D segmentation with UTTO, from Python.

Three lines refine a frozen backbone's per-view embeddings:

    import utto
    views = utto.tta_plan(points)                                   # identity first
    result = utto.refine(points, [backbone(v["points"]) for v in views], text)

Arrays are NumPy: float32 and C-contiguous inputs are read in place (others are converted once,
listed in ``result.converted_inputs``); result arrays share the C++ result's memory. Options take
the names and defaults of ``utto refine --help`` with ``_`` for ``-``. The GIL is released while
C++ computes. Importing utto loads neither LibTorch nor Open3D.
"""

from ._utto import (  # noqa: F401
    RefineResult,
    View,
    __version__,
    configure_heap,
    encode_text,
    evaluate,
    fuse2d,
    ground,
    read_npy,
    read_ply,
    reconstruct,
    refine,
    segment,
    tta_plan,
    write_ply,
)

__all__ = [
    "RefineResult",
    "View",
    "configure_heap",
    "encode_text",
    "evaluate",
    "fuse2d",
    "ground",
    "read_npy",
    "read_ply",
    "reconstruct",
    "refine",
    "segment",
    "tta_plan",
    "write_ply",
]
