"""A tiny numpy rasteriser for the environments' ``rgb_array`` frames (no pygame needed)."""

import numpy as np

Color = tuple[int, int, int]


class Canvas:
    """An RGB frame with drawing helpers in pixel coordinates (x to the right, y down).

    :param width: frame width in pixels
    :param height: frame height in pixels
    :param background: fill colour
    """

    def __init__(self, width: int, height: int, background: Color = (255, 255, 255)) -> None:
        self.frame = np.empty((height, width, 3), dtype=np.uint8)
        self.frame[:] = background
        self._rows, self._cols = np.mgrid[0:height, 0:width]

    def rectangle(self, x0: float, y0: float, x1: float, y1: float, color: Color) -> None:
        """Fill the axis-aligned rectangle spanning the two corners."""
        height, width, _ = self.frame.shape
        left, right = int(round(max(min(x0, x1), 0))), int(round(min(max(x0, x1), width)))
        top, bottom = int(round(max(min(y0, y1), 0))), int(round(min(max(y0, y1), height)))
        if right > left and bottom > top:
            self.frame[top:bottom, left:right] = color

    def disc(self, cx: float, cy: float, radius: float, color: Color) -> None:
        """Fill a disc."""
        mask = (self._cols - cx) ** 2 + (self._rows - cy) ** 2 <= radius**2
        self.frame[mask] = color

    def ring(self, cx: float, cy: float, radius: float, thickness: float, color: Color) -> None:
        """Draw a circle outline."""
        distance = np.sqrt((self._cols - cx) ** 2 + (self._rows - cy) ** 2)
        self.frame[np.abs(distance - radius) <= thickness / 2] = color

    def line(self, x0: float, y0: float, x1: float, y1: float, thickness: float, color: Color) -> None:
        """Draw a thick segment: every pixel within thickness / 2 of it."""
        dx, dy = x1 - x0, y1 - y0
        length_sq = max(dx * dx + dy * dy, 1e-12)
        t = np.clip(((self._cols - x0) * dx + (self._rows - y0) * dy) / length_sq, 0.0, 1.0)
        px, py = x0 + t * dx, y0 + t * dy
        mask = (self._cols - px) ** 2 + (self._rows - py) ** 2 <= (thickness / 2) ** 2
        self.frame[mask] = color
