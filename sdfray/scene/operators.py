"""Booleans, hard and smooth. ``a | b`` is union(a, b); ``union(a, b, k=0.3)`` blends shapes
and their materials over a band of width k."""

from __future__ import annotations

from .params import check_number
from .sdf import combine


@combine("opUnion", "opSmoothUnion")
def union(k=0.0):
    return {"k": check_number(k, "union.k", nonnegative=True)}


@combine("opIntersection", "opSmoothIntersection")
def intersection(k=0.0):
    return {"k": check_number(k, "intersection.k", nonnegative=True)}


@combine("opDifference", "opSmoothDifference")
def difference(k=0.0):
    """The first shape minus the others; the result keeps the first shape's material."""
    return {"k": check_number(k, "difference.k", nonnegative=True)}
