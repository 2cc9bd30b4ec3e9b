"""Small synthetic SUMO networks for the tests, built with netconvert / netgenerate."""

from __future__ import annotations

import math
from pathlib import Path

from sumo_lpv.sumo import binaries
from sumo_lpv.sumo.netbuild.plainxml import Edge, Node, build_plain

CURVE_RADIUS = 40.0  # m, of the middle edge of the curve network


def _build(folder: Path, name: str, nodes, edges) -> Path:
    return build_plain(folder, name, nodes, edges,
                       ["--no-turnarounds", "true", "--offset.disable-normalization", "true"],
                       tll=(folder / f"{name}.tll.xml").exists())


def straight(folder: Path) -> Path:
    """A straight two-lane road, 500 m, in two edges A->B->C, 13.89 m/s."""
    nodes = [Node("A", 0, 0, "priority"), Node("B", 250, 0, "priority"),
             Node("C", 500, 0, "priority")]
    edges = [Edge("AB", "A", "B", 2, 13.89), Edge("BC", "B", "C", 2, 13.89)]
    return _build(folder, "straight", nodes, edges)


def curve(folder: Path) -> Path:
    """60 m straight, a 90 deg left arc of radius CURVE_RADIUS (one edge), 60 m straight."""
    r = CURVE_RADIUS
    arc = tuple((60 + r * math.sin(t), r - r * math.cos(t))
                for t in [i * (math.pi / 2) / 40 for i in range(41)])
    nodes = [Node("A", 0, 0, "priority"), Node("B", 60, 0, "priority"),
             Node("C", 60 + r, r, "priority"), Node("D", 60 + r, r + 60, "priority")]
    edges = [Edge("AB", "A", "B", 1, 8.33), Edge("BC", "B", "C", 1, 8.33, shape=arc),
             Edge("CD", "C", "D", 1, 8.33)]
    return _build(folder, "curve", nodes, edges)


def ring(folder: Path) -> Path:
    """A one-lane ring of radius 50 m in two half circles."""
    r = 50.0

    def half(t0):
        return tuple((r * math.cos(t0 + t), r * math.sin(t0 + t))
                     for t in [i * math.pi / 30 for i in range(31)])

    nodes = [Node("E", r, 0, "priority"), Node("W", -r, 0, "priority")]
    edges = [Edge("north", "E", "W", 1, 8.33, shape=half(0.0)),
             Edge("south", "W", "E", 1, 8.33, shape=half(math.pi))]
    return _build(folder, "ring", nodes, edges)


def signalled(folder: Path, red_s: int = 45, green_s: int = 60) -> Path:
    """A straight one-lane road with a traffic light at B (red for ``red_s`` s first)."""
    nodes = [Node("A", 0, 0, "priority"), Node("B", 150, 0, "traffic_light"),
             Node("C", 300, 0, "priority")]
    edges = [Edge("AB", "A", "B", 1, 13.89), Edge("BC", "B", "C", 1, 13.89)]
    _red_then_green(folder / "signalled.tll.xml", red_s, green_s)
    return _build(folder, "signalled", nodes, edges)


def _red_then_green(tll: Path, red_s: int, green_s: int) -> None:
    """A program for the one-link light at node B: red, green, 3 s amber."""
    tll.parent.mkdir(parents=True, exist_ok=True)
    tll.write_text(
        '<tlLogics>\n<tlLogic id="B" type="static" programID="test" offset="0">\n'
        f'  <phase duration="{red_s}" state="r"/>\n  <phase duration="{green_s}" state="G"/>\n'
        '  <phase duration="3" state="y"/>\n</tlLogic>\n</tlLogics>\n')


def grid3(folder: Path) -> Path:
    """netgenerate's 3 x 3 grid, 150 m blocks, 2 lanes, traffic lights at every junction."""
    folder.mkdir(parents=True, exist_ok=True)
    binaries.run("netgenerate", "--grid", "--grid.number", "3", "--grid.length", "150",
                 "--default.lanenumber", "2", "--default.speed", "13.89",
                 "--default-junction-type", "traffic_light", "--no-turnarounds", "true",
                 "--tls.cycle.time", "60", "-o", "grid3.net.xml", cwd=folder)
    return folder / "grid3.net.xml"


def spider(folder: Path) -> Path:
    """netgenerate's spider web of 6 arms and 3 circles 70 m apart, 2 lanes each way, no
    centre, signals: junction lanes meet the next edges at kinks and links of one lane
    start alike (benchmarks/bench_parity.py's spider2)."""
    folder.mkdir(parents=True, exist_ok=True)
    binaries.run("netgenerate", "--spider", "--seed", "2", "--spider.arm-number", "6",
                 "--spider.circle-number", "3", "--spider.space-radius", "70",
                 "--default.lanenumber", "2", "--spider.omit-center", "true",
                 "--default-junction-type", "traffic_light", "--tls.cycle.time", "60",
                 "-o", "spider.net.xml", cwd=folder)
    return folder / "spider.net.xml"


def _netconvert(folder: Path, name: str, nodes: str, edges: str, *options: str) -> Path:
    """netconvert plain XML given as text (the <node>/<edge> elements) into name.net.xml."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.nod.xml").write_text(f"<nodes>\n{nodes}\n</nodes>\n")
    (folder / f"{name}.edg.xml").write_text(f"<edges>\n{edges}\n</edges>\n")
    binaries.run("netconvert", "--node-files", f"{name}.nod.xml", "--edge-files",
                 f"{name}.edg.xml", "--offset.disable-normalization", "true", *options,
                 "-o", f"{name}.net.xml", cwd=folder)
    return folder / f"{name}.net.xml"


def bus_lanes(folder: Path) -> Path:
    """A->B on two lanes, lane 0 a bus lane; B->C a bus-only shortcut; cars go round by
    B->D->C (longer); C->E onwards. No turnarounds."""
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 200, 0), ("C", 400, 0), ("D", 300, 120),
                       ("E", 600, 0)))
    edges = (
        '<edge id="AB" from="A" to="B" numLanes="2" speed="13.89">'
        '<lane index="0" allow="bus"/></edge>\n'
        '<edge id="BC" from="B" to="C" numLanes="1" speed="13.89" allow="bus"/>\n'
        '<edge id="BD" from="B" to="D" numLanes="1" speed="13.89"/>\n'
        '<edge id="DC" from="D" to="C" numLanes="1" speed="13.89"/>\n'
        '<edge id="CE" from="C" to="E" numLanes="1" speed="13.89"/>')
    return _netconvert(folder, "bus_lanes", nodes, edges, "--no-turnarounds", "true")


def dead_end(folder: Path, lanes: int) -> Path:
    """A 150 m two-way road A<->B with ``lanes`` lanes each way, B a dead end: the only
    way on from AB is the turnaround at B onto BA."""
    nodes = '<node id="A" x="0" y="0" type="priority"/>\n<node id="B" x="150" y="0" ' \
            'type="dead_end"/>'
    edges = (f'<edge id="AB" from="A" to="B" numLanes="{lanes}" speed="13.89"/>\n'
             f'<edge id="BA" from="B" to="A" numLanes="{lanes}" speed="13.89"/>')
    return _netconvert(folder, f"dead_end{lanes}", nodes, edges)


def sharp_corner(folder: Path) -> Path:
    """One-lane roads A->B->C with a 90 deg right corner at B of 2 m kerb radius."""
    nodes = '<node id="A" x="0" y="0" type="priority"/>\n' \
            '<node id="B" x="120" y="0" type="priority" radius="2"/>\n' \
            '<node id="C" x="120" y="-120" type="priority"/>'
    edges = ('<edge id="AB" from="A" to="B" numLanes="1" speed="13.89"/>\n'
             '<edge id="BC" from="B" to="C" numLanes="1" speed="13.89"/>')
    return _netconvert(folder, "sharp_corner", nodes, edges, "--no-turnarounds", "true")


def acute_corner(folder: Path) -> Path:
    """Two-lane roads A->B->C with a 135 deg right corner at B of 2 m kerb radius (as where
    a grid street meets a diagonal avenue)."""
    nodes = '<node id="A" x="0" y="0" type="priority"/>\n' \
            '<node id="B" x="120" y="0" type="priority" radius="2"/>\n' \
            '<node id="C" x="35.15" y="-84.85" type="priority"/>'
    edges = ('<edge id="AB" from="A" to="B" numLanes="2" speed="13.89"/>\n'
             '<edge id="BC" from="B" to="C" numLanes="2" speed="13.89"/>')
    return _netconvert(folder, "acute_corner", nodes, edges, "--no-turnarounds", "true")


def left_turn_lane(folder: Path) -> Path:
    """Two-lane roads A->B->C (250 m, 150 m); at C a one-lane road left to D (150 m, the
    turn only from lane 1 of BC) and one straight on to E (200 m)."""
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 250, 0), ("C", 400, 0), ("D", 400, 150),
                       ("E", 600, 0)))
    edges = ('<edge id="AB" from="A" to="B" numLanes="2" speed="13.89"/>\n'
             '<edge id="BC" from="B" to="C" numLanes="2" speed="13.89"/>\n'
             '<edge id="CD" from="C" to="D" numLanes="1" speed="13.89"/>\n'
             '<edge id="CE" from="C" to="E" numLanes="1" speed="13.89"/>')
    return _netconvert(folder, "left_turn_lane", nodes, edges, "--no-turnarounds", "true")


def two_way_corner(folder: Path) -> Path:
    """Two-way roads with one lane each way, A<->B<->C, a 90 deg right corner at B (A->B->C)
    of 2 m kerb radius: the corner's outside is the oncoming lane."""
    nodes = '<node id="A" x="0" y="0" type="priority"/>\n' \
            '<node id="B" x="120" y="0" type="priority" radius="2"/>\n' \
            '<node id="C" x="120" y="-120" type="priority"/>'
    edges = "\n".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.89"/>'
                      for a, b in ("AB", "BA", "BC", "CB"))
    return _netconvert(folder, "two_way_corner", nodes, edges, "--no-turnarounds", "true")


def signal_before_slow_street(folder: Path) -> Path:
    """One-lane roads A->B->C->D at 13.89 m/s, 150 m and 10 m, then 140 m at 4.5 m/s (a
    slow street 10 m past the line, as a tight turn beyond a wide junction), under a
    traffic light at B: green 100 s, amber 3 s, red 100 s."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "signal_before_slow_street.tll.xml").write_text(
        '<tlLogics>\n<tlLogic id="B" type="static" programID="p" offset="0">\n'
        '  <phase duration="100" state="G"/>\n  <phase duration="3" state="y"/>\n'
        '  <phase duration="100" state="r"/>\n</tlLogic>\n</tlLogics>\n')
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="0" type="{kind}"/>' for n, x, kind in
                      (("A", 0, "priority"), ("B", 150, "traffic_light"),
                       ("C", 160, "priority"), ("D", 300, "priority")))
    edges = ('<edge id="AB" from="A" to="B" numLanes="1" speed="13.89"/>\n'
             '<edge id="BC" from="B" to="C" numLanes="1" speed="13.89"/>\n'
             '<edge id="CD" from="C" to="D" numLanes="1" speed="4.5"/>')
    return _netconvert(folder, "signal_before_slow_street", nodes, edges, "--no-turnarounds",
                       "true", "--tllogic-files", "signal_before_slow_street.tll.xml")


def two_signals(folder: Path, gap: float = 7.0, red_s: int = 40) -> Path:
    """A->B->C->D on one lane; signals at B (always green) and, ``gap`` m later, at C (red
    for ``red_s`` s first, then green)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "two_signals.tll.xml").write_text(
        '<tlLogics>\n<tlLogic id="B" type="static" programID="p" offset="0">\n'
        '  <phase duration="1000" state="G"/>\n</tlLogic>\n'
        '<tlLogic id="C" type="static" programID="p" offset="0">\n'
        f'  <phase duration="{red_s}" state="r"/>\n  <phase duration="1000" state="G"/>\n'
        '</tlLogic>\n</tlLogics>\n')
    nodes = '<node id="A" x="0" y="0" type="priority"/>\n' \
            '<node id="B" x="150" y="0" type="traffic_light"/>\n' \
            f'<node id="C" x="{150 + gap}" y="0" type="traffic_light"/>\n' \
            f'<node id="D" x="{300 + gap}" y="0" type="priority"/>'
    edges = ('<edge id="AB" from="A" to="B" numLanes="1" speed="13.89"/>\n'
             '<edge id="BC" from="B" to="C" numLanes="1" speed="13.89"/>\n'
             '<edge id="CD" from="C" to="D" numLanes="1" speed="13.89"/>')
    return _netconvert(folder, "two_signals", nodes, edges, "--no-turnarounds", "true",
                       "--tllogic-files", "two_signals.tll.xml", "--junctions.corner-detail",
                       "0", "--no-internal-links", "false")


def crossroads(folder: Path, minor_lanes: int = 1) -> Path:
    """A priority crossroads C, 200 m arms: W<->C<->E the major road of one lane each way,
    N<->C<->S the minor one (it yields) of ``minor_lanes``; a left turn W->C->N waits for
    the oncoming E->W traffic at its internal stop (with a wide minor road, far enough into
    the junction that a car waiting there has left its first internal lane)."""
    arms = (("W", -200, 0), ("E", 200, 0), ("N", 0, 200), ("S", 0, -200))
    nodes = '<node id="C" x="0" y="0" type="priority"/>\n' + "\n".join(
        f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in arms)

    def edge(a: str, b: str) -> str:
        major = "W" in a + b or "E" in a + b
        return (f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="{1 if major else minor_lanes}"'
                f' speed="13.89" priority="{2 if major else 1}"/>')

    edges = "\n".join(edge(a, b) for n, _, _ in arms for a, b in ((n, "C"), ("C", n)))
    return _netconvert(folder, f"crossroads{minor_lanes}", nodes, edges, "--no-turnarounds",
                       "true")


def turn_lane_beside_bus_lane(folder: Path) -> Path:
    """A->B (150 m, two lanes, lane 1 a bus lane), B->C (60 m, two lanes); at C a one-lane
    road left to D (150 m, the turn only from lane 1 of BC) and one straight on to E
    (190 m): a car from AB must change to lane 1 on the short BC for the left turn."""
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 150, 0), ("C", 210, 0), ("D", 210, 150),
                       ("E", 400, 0)))
    edges = ('<edge id="AB" from="A" to="B" numLanes="2" speed="13.89">'
             '<lane index="1" allow="bus"/></edge>\n'
             '<edge id="BC" from="B" to="C" numLanes="2" speed="13.89"/>\n'
             '<edge id="CD" from="C" to="D" numLanes="1" speed="13.89"/>\n'
             '<edge id="CE" from="C" to="E" numLanes="1" speed="13.89"/>')
    return _netconvert(folder, "turn_lane_beside_bus_lane", nodes, edges,
                       "--no-turnarounds", "true")


def left_turn_after_chamfer(folder: Path) -> Path:
    """Three-lane roads A->B->C (150 m each) and C->X (16 m, as a city grid's chamfer edge);
    at X a one-lane road left to D (the turn only from lane 2) and a two-lane one straight
    on to E."""
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 150, 0), ("C", 300, 0), ("X", 316, 0),
                       ("D", 316, 150), ("E", 500, 0)))
    edges = "\n".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="{n}" speed="13.89"/>'
                      for a, b, n in (("A", "B", 3), ("B", "C", 3), ("C", "X", 3),
                                      ("X", "D", 1), ("X", "E", 2)))
    return _netconvert(folder, "left_turn_after_chamfer", nodes, edges,
                       "--no-turnarounds", "true")


def crossroads_behind_a_junction(folder: Path) -> Path:
    """``crossroads`` whose oncoming arm comes through a second junction X 16 m east of C
    (as a city grid's junction before an avenue's): E->X (200 m), X->C (16 m), a minor road
    S2->X joining at X."""
    arms = (("W", -200, 0), ("N", 0, 200), ("S", 0, -200), ("X", 16, 0), ("E", 216, 0),
            ("S2", 16, -150))
    nodes = '<node id="C" x="0" y="0" type="priority"/>\n' + "\n".join(
        f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in arms)

    def edge(a: str, b: str, major: bool) -> str:
        return (f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.89"'
                f' priority="{2 if major else 1}"/>')

    pairs = [("W", "C", True), ("C", "W", True), ("X", "C", True), ("C", "X", True),
             ("E", "X", True), ("X", "E", True), ("N", "C", False), ("C", "N", False),
             ("S", "C", False), ("C", "S", False), ("S2", "X", False)]
    edges = "\n".join(edge(a, b, major) for a, b, major in pairs)
    return _netconvert(folder, "crossroads_behind_a_junction", nodes, edges,
                       "--no-turnarounds", "true")


def swap_lanes(folder: Path, length: float = 150.0) -> Path:
    """Two-lane roads A->B->C (250 m, ``length`` m); at C a one-lane road left to D (from
    lane 1 only) and one right to F (from lane 0 only), 150 m each; apart from them a
    one-lane road G->H (1500 m) for an ego out of the way."""
    c = 250 + length
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 250, 0), ("C", c, 0), ("D", c, 150),
                       ("F", c, -150), ("G", 0, 500), ("H", 1500, 500)))
    edges = ('<edge id="AB" from="A" to="B" numLanes="2" speed="13.89"/>\n'
             '<edge id="BC" from="B" to="C" numLanes="2" speed="13.89"/>\n'
             '<edge id="CD" from="C" to="D" numLanes="1" speed="13.89"/>\n'
             '<edge id="CF" from="C" to="F" numLanes="1" speed="13.89"/>\n'
             '<edge id="GH" from="G" to="H" numLanes="1" speed="13.89"/>')
    return _netconvert(folder, "swap_lanes", nodes, edges, "--no-turnarounds", "true")


def signal_queue(folder: Path, red_s: int = 60, green_s: int = 40) -> Path:
    """A one-lane road A->B (300 m) with a traffic light at B (red for ``red_s`` s first,
    then green for ``green_s`` s), B->C (150 m) on, 13.89 m/s; apart from them a one-lane
    road G->H (2000 m) for an ego out of the way."""
    nodes = [Node("A", 0, 0, "priority"), Node("B", 300, 0, "traffic_light"),
             Node("C", 450, 0, "priority"), Node("G", 0, 500, "priority"),
             Node("H", 2000, 500, "priority")]
    edges = [Edge("AB", "A", "B", 1, 13.89), Edge("BC", "B", "C", 1, 13.89),
             Edge("GH", "G", "H", 1, 13.89)]
    _red_then_green(folder / "signal_queue.tll.xml", red_s, green_s)
    return _build(folder, "signal_queue", nodes, edges)


def two_lane_move(folder: Path) -> Path:
    """A one-lane road A->B (150 m) joins the three-lane B->C (150 m) on its lane 2 only;
    at C a one-lane road right to D (from lane 0 only, 150 m) and a two-lane one straight on
    to E (from lanes 1 and 2): A->B->C->D crosses two lanes on BC, as the only edge
    between a left turn onto the leftmost lane and a right turn from the rightmost one
    (netgenerate's rand networks, three lanes, seed 3: -283 -> -254 -> -211)."""
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 150, 0), ("C", 300, 0), ("D", 300, -150),
                       ("E", 450, 0)))
    edges = "\n".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="{n}" speed="13.89"/>'
                      for a, b, n in (("A", "B", 1), ("B", "C", 3), ("C", "D", 1),
                                      ("C", "E", 2)))
    (folder / "two_lane_move.con.xml").parent.mkdir(parents=True, exist_ok=True)
    (folder / "two_lane_move.con.xml").write_text(
        "<connections>\n" + "".join(
            f'<connection from="{a}" to="{b}" fromLane="{i}" toLane="{j}"/>\n'
            for a, b, i, j in (("AB", "BC", 0, 2), ("BC", "CD", 0, 0), ("BC", "CE", 1, 0),
                               ("BC", "CE", 2, 1))) + "</connections>\n")
    return _netconvert(folder, "two_lane_move", nodes, edges, "--no-turnarounds", "true",
                       "--connection-files", "two_lane_move.con.xml")


def turnaround_across(folder: Path) -> Path:
    """Two-way roads of three lanes each way, A<->B (150 m) and B<->C (150 m), and one of
    one lane each way B<->D (150 m, to the right): at the priority junction B SUMO's
    turnaround (AB onto BA) is from AB's lane 2 only, and a car whose steering needs a
    wider half circle turns round from a lane further right, across the lanes beside it
    going straight on to C."""
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 150, 0), ("C", 300, 0), ("D", 150, -150)))
    edges = "\n".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="{n}" speed="13.89"/>'
                      for a, b, n in (("A", "B", 3), ("B", "A", 3), ("B", "C", 3),
                                      ("C", "B", 3), ("B", "D", 1), ("D", "B", 1)))
    return _netconvert(folder, "turnaround_across", nodes, edges)


def shared_lanes(folder: Path, short: bool = False) -> Path:
    """A->B (200 m, one lane each way), then B->C (about 193 m; with ``short``, A->B two
    lanes and B->C 20 m, C->D 100 m to the left and C->E straight on) with two lanes that
    SUMO's bidi edges share with C->B: BC's lane 0 is CB's lane 1, BC's lane 1 CB's lane 0
    (as the tram track that Berlin's Dörpfeldstraße shares with its left-turn lane)."""
    c = 220 if short else 400
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 200, 0), ("C", c, 0), ("D", c, 100),
                       ("E", c + 100, 0)))
    ab = 2 if short else 1
    edges = "\n".join(
        f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="{n}" speed="13.89"{extra}/>'
        for a, b, n, extra in (("A", "B", ab, ""), ("B", "A", 1, ""),
                               ("B", "C", 2, ' spreadType="center" bidi="CB"'),
                               ("C", "B", 2, ' spreadType="center" bidi="BC"'))
        + ((("C", "D", 1, ""), ("C", "E", 1, "")) if short else ()))
    return _netconvert(folder, "shared_lanes", nodes, edges)
