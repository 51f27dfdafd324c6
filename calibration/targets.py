"""Calibration targets and the package's own target frame.

Target frame (both kinds): origin at the centre of the target, x to the right and y up as seen when looking
at the printed face, z out of the face towards the viewer [m]. It does not depend on a detector's
conventions; `tests/calibration/test_targets.py` pins it against pupil-apriltags and OpenCV's ChArUco
detector on rendered images.

- AprilTag: the official tag image (OpenCV's DICT_APRILTAG_* images rotated 180 deg). `size_m` is the side
  of the black square. Corners in the order pupil-apriltags reports them: bottom-left, bottom-right,
  top-right, top-left of the tag, i.e. (-s/2, -s/2), (s/2, -s/2), (s/2, s/2), (-s/2, s/2).
- ChArUco: OpenCV's `CharucoBoard((nx, ny), square_m, marker_m, dictionary)` as `generateImage` draws it;
  corner id k is inner corner (col, row) = (k % (nx - 1), k // (nx - 1)) counted from the top-left, at
  ((col + 1) square_m - nx square_m / 2, ny square_m / 2 - (row + 1) square_m, 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from calibration.errors import TargetError

APRILTAG_FAMILIES: dict[str, tuple[str, int]] = {
    "tag36h11": ("DICT_APRILTAG_36h11", 6),
    "tag25h9": ("DICT_APRILTAG_25h9", 5),
    "tag16h5": ("DICT_APRILTAG_16h5", 4),
}
"""Supported AprilTag families -> (OpenCV dictionary used to draw it, data bits per side)."""

_ARUCO_SIZES = {"4X4": (50, 100, 250, 1000), "5X5": (50, 100, 250, 1000), "6X6": (50, 100, 250, 1000),
                "7X7": (50, 100, 250, 1000)}
ARUCO_DICTIONARIES: tuple[str, ...] = tuple(
    [f"DICT_{s}_{n}" for s, ns in _ARUCO_SIZES.items() for n in ns]
    + ["DICT_ARUCO_ORIGINAL", "DICT_ARUCO_MIP_36h12", "DICT_APRILTAG_16h5", "DICT_APRILTAG_25h9",
       "DICT_APRILTAG_36h10", "DICT_APRILTAG_36h11"]
)
"""OpenCV predefined dictionary names accepted for ChArUco boards."""


@dataclass(frozen=True)
class TargetTexture:
    """A printable image of a target and where it lies in the target frame.

    Attributes:
        image: (H, W) uint8 grey image, row 0 at the top.
        width_m: physical width of the whole image [m]; it spans x in [-width_m/2, width_m/2].
        height_m: physical height [m]; it spans y in [-height_m/2, height_m/2], row 0 at y = +height_m/2.
    """

    image: np.ndarray
    width_m: float
    height_m: float


@dataclass(frozen=True)
class AprilTagTarget:
    """A single AprilTag.

    Attributes:
        family: AprilTag family name, one of `APRILTAG_FAMILIES`.
        id: tag id.
        size_m: side of the black square [m].
    """

    family: str
    id: int
    size_m: float

    def __post_init__(self) -> None:
        if self.family not in APRILTAG_FAMILIES:
            raise TargetError(f"unknown AprilTag family {self.family!r}; available: {', '.join(APRILTAG_FAMILIES)}")
        if not (isinstance(self.id, (int, np.integer)) and self.id >= 0):
            raise TargetError(f"AprilTag id must be a non-negative integer, got {self.id!r}")
        if not (np.isfinite(self.size_m) and self.size_m > 0):
            raise TargetError(f"AprilTag size_m must be positive [m], got {self.size_m!r}")

    kind = "apriltag"

    @property
    def cells(self) -> int:
        """Cells across the black square (data bits plus the one-cell black border on each side)."""
        return APRILTAG_FAMILIES[self.family][1] + 2

    @property
    def max_corners(self) -> int:
        """Number of corners a full detection gives."""
        return 4

    def corner_points(self) -> np.ndarray:
        """(4, 3) corners in the target frame [m], in pupil-apriltags' order (BL, BR, TR, TL)."""
        h = self.size_m / 2
        return np.array([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]])

    def object_points(self, ids: np.ndarray) -> np.ndarray:
        """(N, 3) target-frame points of corner indices `ids` (0..3) [m]."""
        return self.corner_points()[np.asarray(ids, int)]

    def texture(self, px_per_cell: int = 32, margin_cells: int = 2) -> TargetTexture:
        """The official tag image with a white margin of `margin_cells` cells on every side."""
        import cv2

        dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, APRILTAG_FAMILIES[self.family][0]))
        side = self.cells * px_per_cell
        tag = cv2.aruco.generateImageMarker(dictionary, int(self.id), side, borderBits=1)
        tag = np.ascontiguousarray(np.rot90(tag, 2))  # OpenCV draws AprilTags rotated 180 deg
        pad = margin_cells * px_per_cell
        image = np.pad(tag, pad, constant_values=255)
        extent = self.size_m * (self.cells + 2 * margin_cells) / self.cells
        return TargetTexture(image=image, width_m=extent, height_m=extent)

    def to_dict(self) -> dict[str, Any]:
        """The `target.yaml` mapping of this target."""
        return {"type": "apriltag", "family": self.family, "id": int(self.id), "size_m": float(self.size_m)}


@dataclass(frozen=True)
class CharucoTarget:
    """An OpenCV ChArUco board.

    Attributes:
        squares: (nx, ny) squares across and down.
        square_m: chessboard square side [m].
        marker_m: ArUco marker side [m], smaller than `square_m`.
        dictionary: OpenCV predefined dictionary name, e.g. "DICT_5X5_100".
    """

    squares: tuple[int, int]
    square_m: float
    marker_m: float
    dictionary: str

    kind = "charuco"

    def __post_init__(self) -> None:
        if self.dictionary not in ARUCO_DICTIONARIES:
            raise TargetError(f"unknown dictionary {self.dictionary!r}; available: {', '.join(ARUCO_DICTIONARIES)}")
        sq = tuple(self.squares)
        if len(sq) != 2 or any(int(n) != n or n < 2 for n in sq):
            raise TargetError(f"squares must be two integers >= 2 [nx, ny], got {list(self.squares)!r}")
        object.__setattr__(self, "squares", (int(sq[0]), int(sq[1])))
        if not (np.isfinite(self.square_m) and self.square_m > 0):
            raise TargetError(f"square_m must be positive [m], got {self.square_m!r}")
        if not (np.isfinite(self.marker_m) and 0 < self.marker_m < self.square_m):
            raise TargetError(f"marker_m must be positive and smaller than square_m={self.square_m}, "
                              f"got {self.marker_m!r}")

    @property
    def max_corners(self) -> int:
        """Number of inner chessboard corners."""
        return (self.squares[0] - 1) * (self.squares[1] - 1)

    def object_points(self, ids: np.ndarray) -> np.ndarray:
        """(N, 3) target-frame points of ChArUco corner ids [m]."""
        ids = np.asarray(ids, int).reshape(-1)
        nx, ny = self.squares
        if np.any((ids < 0) | (ids >= self.max_corners)):
            raise TargetError(f"ChArUco corner ids must be in 0..{self.max_corners - 1}, got {ids.tolist()}")
        col, row = ids % (nx - 1), ids // (nx - 1)
        x = (col + 1) * self.square_m - nx * self.square_m / 2
        y = ny * self.square_m / 2 - (row + 1) * self.square_m
        return np.stack([x, y, np.zeros_like(x, dtype=float)], axis=1).astype(float)

    def cv_board(self):
        """The OpenCV `cv2.aruco.CharucoBoard` of this target."""
        import cv2

        dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, self.dictionary))
        return cv2.aruco.CharucoBoard(self.squares, float(self.square_m), float(self.marker_m), dictionary)

    def texture(self, px_per_square: int = 80, margin_squares: float = 0.5) -> TargetTexture:
        """The board image as OpenCV draws it, with a white margin of `margin_squares` squares."""
        nx, ny = self.squares
        board_img = self.cv_board().generateImage((nx * px_per_square, ny * px_per_square), marginSize=0)
        pad = round(margin_squares * px_per_square)
        image = np.pad(board_img, pad, constant_values=255)
        m = 2 * pad / px_per_square * self.square_m
        return TargetTexture(image=image, width_m=nx * self.square_m + m, height_m=ny * self.square_m + m)

    def to_dict(self) -> dict[str, Any]:
        """The `target.yaml` mapping of this target."""
        return {"type": "charuco", "squares": list(self.squares), "square_m": float(self.square_m),
                "marker_m": float(self.marker_m), "dictionary": self.dictionary}


Target = AprilTagTarget | CharucoTarget


def target_from_dict(data: Any) -> Target:
    """Build a target from its `target.yaml` mapping; raises `TargetError` naming the bad key."""
    if not isinstance(data, dict):
        raise TargetError(f"target must be a mapping with a 'type' key, got {type(data).__name__}")
    kind = data.get("type")
    try:
        if kind == "apriltag":
            _require(data, ("family", "id", "size_m"))
            return AprilTagTarget(family=str(data["family"]), id=int(data["id"]), size_m=float(data["size_m"]))
        if kind == "charuco":
            _require(data, ("squares", "square_m", "marker_m", "dictionary"))
            squares = data["squares"]
            if not isinstance(squares, (list, tuple)) or len(squares) != 2:
                raise TargetError(f"squares must be a list [nx, ny], got {squares!r}")
            return CharucoTarget(squares=tuple(squares), square_m=float(data["square_m"]),
                                 marker_m=float(data["marker_m"]), dictionary=str(data["dictionary"]))
    except (TypeError, ValueError) as exc:
        if isinstance(exc, TargetError):
            raise
        raise TargetError(f"bad target value: {exc}") from None
    raise TargetError(f"unknown target type {kind!r}; available: apriltag, charuco")


def _require(data: dict, keys: tuple[str, ...]) -> None:
    missing = [k for k in keys if k not in data]
    if missing:
        raise TargetError(f"target of type {data['type']!r} is missing {', '.join(missing)}")
