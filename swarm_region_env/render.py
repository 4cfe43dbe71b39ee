"""Drawing with pygame-ce: walls, the current region boundary, robots coloured inside/outside,
and spacing violations as lines. ``rgb_array`` returns (H, W, 3) uint8; ``human`` opens a window.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

INSIDE = (40, 150, 60)
OUTSIDE = (210, 50, 40)
WALL = (90, 90, 90)
REGION = (30, 80, 200)
VIOLATION = (240, 150, 0)
BACKGROUND = (255, 255, 255)


@dataclass
class Frame:
    """What one picture shows, all in the world frame (m)."""

    positions: np.ndarray  # (N, 2)
    inside: np.ndarray  # (N,) bool
    radius: float
    boundaries: list[np.ndarray]  # closed polylines (P, 2)
    walls: list[tuple[float, float, float, float]]
    violation_pairs: np.ndarray  # (P, 2) robot indices
    time: float


def view_box(boundaries: list[np.ndarray], walls: list[tuple[float, float, float, float]], margin: float = 0.5
             ) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max), m: the box around world-frame curves (P, 2) and wall rectangles."""
    pts = [np.concatenate(boundaries)] if boundaries else []
    pts += [np.array([[x0, y0], [x1, y1]]) for x0, x1, y0, y1 in walls]
    allp = np.concatenate(pts) if pts else np.zeros((1, 2))
    lo, hi = allp.min(axis=0) - margin, allp.max(axis=0) + margin
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


class Renderer:
    """Maps the view box (m) to pixels and draws :class:`Frame` objects.

    Args:
        mode: ``"rgb_array"`` or ``"human"``. view: (x_min, x_max, y_min, y_max), m.
        width: picture width in pixels; the height follows the view's aspect ratio.
    """

    def __init__(self, mode: str, view: tuple[float, float, float, float] = (-5.0, 15.0, -5.0, 5.0),
                 width: int = 800, fps: int = 30) -> None:
        if mode == "rgb_array" and "SDL_VIDEODRIVER" not in os.environ:
            os.environ["SDL_VIDEODRIVER"] = "dummy"
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        self._pg = pygame
        self.mode = mode
        self.view = view
        self.fps = fps
        self.width = width
        self.height = round(width * (view[3] - view[2]) / (view[1] - view[0]))
        self.scale = width / (view[1] - view[0])
        pygame.init()
        if mode == "human":
            self.window = pygame.display.set_mode((self.width, self.height))
            pygame.display.set_caption("swarm_region_v0")
            self.clock = pygame.time.Clock()
        else:
            self.window = None
        self.surface = pygame.Surface((self.width, self.height))
        self._font = None

    def _px(self, xy: np.ndarray) -> np.ndarray:
        x = (xy[..., 0] - self.view[0]) * self.scale
        y = (self.view[3] - xy[..., 1]) * self.scale
        return np.stack([x, y], axis=-1)

    def draw(self, frame: Frame) -> np.ndarray | None:
        pg = self._pg
        surf = self.surface
        surf.fill(BACKGROUND)
        for x0, x1, y0, y1 in frame.walls:
            (px0, py1), (px1, py0) = self._px(np.array([[x0, y1], [x1, y0]]))
            pg.draw.rect(surf, WALL, pg.Rect(px0, py1, px1 - px0, py0 - py1))
        for curve in frame.boundaries:
            pg.draw.lines(surf, REGION, True, self._px(curve).tolist(), 2)
        pix = self._px(frame.positions)
        for i, j in frame.violation_pairs:
            pg.draw.line(surf, VIOLATION, pix[i].tolist(), pix[j].tolist(), 1)
        r = max(1, round(frame.radius * self.scale))
        for p, ok in zip(pix, frame.inside, strict=True):
            pg.draw.circle(surf, INSIDE if ok else OUTSIDE, (float(p[0]), float(p[1])), r)
        if self._font is None:
            pg.font.init()
            self._font = pg.font.Font(None, 22)
        surf.blit(self._font.render(f"t = {frame.time:5.2f} s", True, (0, 0, 0)), (8, 8))
        if self.mode == "human":
            pg.event.pump()
            self.window.blit(surf, (0, 0))
            pg.display.flip()
            self.clock.tick(self.fps)
            return None
        return np.transpose(pg.surfarray.array3d(surf), (1, 0, 2)).copy()

    def close(self) -> None:
        if self.mode == "human":
            self._pg.display.quit()
        self.window = None
