"""networks/barcelona_grid: a network modelled on Barcelona's Eixample (Cerda's grid).

9 x 9 junctions 133.3 m apart (8 x 8 blocks of 113.3 m with 20 m streets); junction corners
cut at 45 deg (turning radius 14 m, no corner detail: the xamfrans, an octagonal junction
with ~20 m chamfers); one-way streets of 3 lanes alternating direction street by street;
Gran Via (the middle row) as a two-way avenue of 3 + 3 lanes; Avinguda Diagonal crossing the
grid at 45 deg, two-way 2 + 2 lanes, through mid-block junctions at 45 deg; a two-way
perimeter of 2 + 2 lanes so that every street can be reached. 30 km/h on streets, 50 km/h on
the avenues. Every junction has a traffic light with a 90 s fixed cycle; along every row
street the offsets follow its direction at 30 km/h (133.3 m / 8.33 m/s = 16 s a block), a
green wave.
"""

from __future__ import annotations

import itertools
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from sumo_lpv.sumo.netbuild.plainxml import Edge, Node, build_plain

PITCH = 133.3  # m, junction to junction
SIZE = 9  # junctions per side (8 blocks)
MIDDLE = SIZE // 2  # the Gran Via row
STREET_SPEED = 30 / 3.6
AVENUE_SPEED = 50 / 3.6
CYCLE = 90  # s
WAVE_SHIFT = PITCH / STREET_SPEED  # s per block along a row street
CORNER_RADIUS = 14.0  # m
NAME = "barcelona_grid"
OPTIONS = [
    "--no-turnarounds", "true",
    "--junctions.corner-detail", "0",
    "--default.lanewidth", "3.2",
    "--tls.cycle.time", str(CYCLE),
    "--tls.yellow.time", "3",
    "--offset.disable-normalization", "true",
]


def _grid(i: int, j: int) -> str:
    return f"g{i}_{j}"


def _two_way_row(j: int) -> bool:
    return j in (0, MIDDLE, SIZE - 1)


def _two_way_column(i: int) -> bool:
    return i in (0, SIZE - 1)


def row_direction(j: int) -> int:
    """+1 eastbound, -1 westbound, 0 two-way."""
    return 0 if _two_way_row(j) else (1 if j % 2 == 0 else -1)


def column_direction(i: int) -> int:
    """+1 northbound, -1 southbound, 0 two-way."""
    return 0 if _two_way_column(i) else (1 if i % 2 == 0 else -1)


def layout() -> tuple[list[Node], list[Edge]]:
    """Nodes and edges of the network (plain coordinates in m)."""
    nodes = {(_grid(i, j)): Node(_grid(i, j), i * PITCH, j * PITCH, radius=CORNER_RADIUS)
             for i in range(SIZE) for j in range(SIZE)}
    # Diagonal y = x - PITCH/2 crosses row j at x = (j + 0.5) P and column i at y = (i - 0.5) P
    diagonal = []
    for k in range(1, 2 * (SIZE - 1) + 1):
        x = k * PITCH / 2
        node = Node(f"d{k}", x, x - PITCH / 2, radius=8.0)
        nodes[node.id] = node
        diagonal.append(node)
    on_row = {j: [nodes[_grid(i, j)] for i in range(SIZE)] for j in range(SIZE)}
    on_column = {i: [nodes[_grid(i, j)] for j in range(SIZE)] for i in range(SIZE)}
    for node in diagonal:
        k = int(node.id[1:])
        if k % 2:
            on_row[(k - 1) // 2].append(node)
        else:
            on_column[k // 2].append(node)
    edges: list[Edge] = []

    def street(prefix, chain, direction, lanes, two_way_lanes, speed, priority, name, tags):
        for idx, (a, b) in enumerate(itertools.pairwise(chain)):
            if direction >= 0:
                edges.append(Edge(f"{prefix}{tags[0]}{idx}", a.id, b.id,
                                  lanes if direction else two_way_lanes, speed, priority, name))
            if direction <= 0:
                edges.append(Edge(f"{prefix}{tags[1]}{idx}", b.id, a.id,
                                  lanes if direction else two_way_lanes, speed, priority, name))

    for j, chain in on_row.items():
        chain.sort(key=lambda n: n.x)
        gran_via = j == MIDDLE
        street(f"R{j}", chain, row_direction(j), 3, 3 if gran_via else 2,
               AVENUE_SPEED if gran_via else STREET_SPEED, 3 if gran_via else 2,
               "Gran Via" if gran_via else f"Row {j}", ("e", "w"))
    for i, chain in on_column.items():
        chain.sort(key=lambda n: n.y)
        street(f"C{i}", chain, column_direction(i), 3, 2, STREET_SPEED, 2, f"Column {i}",
               ("n", "s"))
    street("D", diagonal, 0, 2, 2, AVENUE_SPEED, 3, "Avinguda Diagonal", ("ne", "sw"))
    return list(nodes.values()), edges


def offset(node_id: str) -> int:
    """Green-wave offset [s] of a junction: along its row street, in the row's direction."""
    if not node_id.startswith("g"):
        return 0
    i, j = (int(v) for v in node_id[1:].split("_"))
    blocks = i if row_direction(j) >= 0 else SIZE - 1 - i
    return round(blocks * WAVE_SHIFT) % CYCLE


def build(folder: Path) -> Path:
    """Write the plain files into ``folder`` and build ``barcelona_grid.net.xml`` there."""
    nodes, edges = layout()
    # pass 1: netconvert's own fixed-time programs; pass 2: the same with green-wave offsets
    with tempfile.TemporaryDirectory() as tmp:
        first = build_plain(folder, NAME, nodes, edges, OPTIONS,
                            output=str(Path(tmp) / "pass1.net.xml"))
        programs = ET.parse(first).getroot().findall("tlLogic")
    root = ET.Element("tlLogics")
    for program in programs:
        program.set("offset", str(offset(program.get("id", ""))))
        program.tail = "\n"
        root.append(program)
    root.text = "\n"
    ET.ElementTree(root).write(folder / f"{NAME}.tll.xml", encoding="unicode")
    return build_plain(folder, NAME, nodes, edges, OPTIONS, tll=True)
