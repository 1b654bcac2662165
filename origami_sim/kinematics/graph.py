"""Spanning trees of plates joined by creases (or triangles joined by hinges): the one
routine every model builder grows its kinematic tree with."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.cluster.hierarchy import DisjointSet

IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class SpanningTree:
    """A tree over the nodes, rooted at ``root``.

    Attributes:
        parent: (N,) each node's parent (-1 at the root, -2 where the edges do not reach it).
        via: (N,) the edge to the parent (-1 at the root and where unreached).
        on_tree: (E,) whether each edge is on the tree.
        skipped: edges of the order that closed a loop among those taken before them, in order.
    """

    parent: IntArray
    via: IntArray
    on_tree: NDArray[np.bool_]
    skipped: tuple[int, ...]

    @property
    def connected(self) -> bool:
        return bool((self.parent != -2).all())


def spanning_tree(n: int, ends: IntArray, order: Iterable[int], root: int) -> SpanningTree:
    """The tree Kruskal's rule grows from the edges ``ends`` (E, 2 node indices) taken in
    ``order`` (an edge that closes a loop is skipped; repeats are ignored), then oriented by a
    breadth-first walk from ``root`` (neighbours in the order their edges were taken)."""
    sets = DisjointSet(range(n))
    on_tree = np.zeros(len(ends), dtype=bool)
    nbrs: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    skipped = []
    for e in dict.fromkeys(int(x) for x in order):
        a, b = (int(x) for x in ends[e])
        if not sets.merge(a, b):
            skipped.append(e)
            continue
        on_tree[e] = True
        nbrs[a].append((b, e))
        nbrs[b].append((a, e))
    parent = np.full(n, -2, dtype=np.intp)
    via = np.full(n, -1, dtype=np.intp)
    parent[root] = -1
    queue = deque([root])
    while queue:
        p = queue.popleft()
        for q, e in nbrs[p]:
            if parent[q] == -2:
                parent[q], via[q] = p, e
                queue.append(q)
    return SpanningTree(parent, via, on_tree, tuple(skipped))
