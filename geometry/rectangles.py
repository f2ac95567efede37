"""Axis-aligned tagged rectangles: the building blocks of the planar cross-section."""

from dataclasses import dataclass

from geometry.errors import GeometryError


@dataclass(frozen=True)
class Rect:
    """A tagged rectangle [x0, x1] x [y0, y1] in metres.

    ``field`` names the configuration parameter that sets its size, for error messages.
    """

    tag: int
    x0: float
    x1: float
    y0: float
    y1: float
    field: str = ""

    def overlaps(self, other, tol=1e-12):
        """True when the interiors of both rectangles intersect (touching edges do not count)."""
        return (min(self.x1, other.x1) - max(self.x0, other.x0) > tol
                and min(self.y1, other.y1) - max(self.y0, other.y0) > tol)


def check_disjoint(rects, names):
    """Raise GeometryError naming a field when two rectangles overlap.

    Parameters
    ----------
    rects : sequence of Rect
        The regions, in any order.
    names : mapping of int to str
        Region names for the message.
    """
    for i, a in enumerate(rects):
        for b in rects[i + 1:]:
            if a.overlaps(b):
                raise GeometryError(
                    b.field or a.field,
                    f"the {names[b.tag]} overlaps the {names[a.tag]}; check the dimensions")
