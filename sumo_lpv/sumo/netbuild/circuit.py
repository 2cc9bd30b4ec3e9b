"""networks/paper_circuit: the paper's test circuit as a one-lane, one-way SUMO loop.

The closed circuit of ``sumo_lpv.planning.synthetic.paper_circuit`` (curves of radius 12 to
50 m joined by clothoids) split into four edges at quarter lengths, 30 km/h, no traffic.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sumo_lpv.planning.synthetic import paper_circuit
from sumo_lpv.sumo.netbuild.plainxml import Edge, Node, build_plain

NAME = "paper_circuit"
PARTS = 4
SHAPE_SPACING = 1.0  # m between edge shape points
SPEED = 30 / 3.6


def layout() -> tuple[list[Node], list[Edge]]:
    path = paper_circuit()
    bounds = np.linspace(0.0, path.length, PARTS + 1)
    nodes = [Node(f"n{k}", *path.at(bounds[k])[:2], type="priority") for k in range(PARTS)]
    edges = []
    for k in range(PARTS):
        s = np.arange(bounds[k], bounds[k + 1], SHAPE_SPACING)[1:]
        shape = tuple(path.at(float(v))[:2] for v in s)
        edges.append(Edge(f"e{k}", f"n{k}", f"n{(k + 1) % PARTS}", 1, SPEED, shape=shape))
    return nodes, edges


def build(folder: Path) -> Path:
    nodes, edges = layout()
    return build_plain(folder, NAME, nodes, edges,
                       ["--no-turnarounds", "true", "--offset.disable-normalization", "true",
                        "--default.lanewidth", "3.5"])
