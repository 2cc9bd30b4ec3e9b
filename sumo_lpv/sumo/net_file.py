"""A SUMO network file read once and lightly: its routing graph, and the sumolib network of a
route's neighbourhood cut out of it.

sumolib builds Python objects for every lane shape, junction and connection of a network: on
a 30 000-edge grid (``benchmarks/bench_large.py``) that is ~40 s and ~0.9 GB, more than
SUMO's own load of it (~23 s); this module's pass ~10 s and ~0.35 GB, the file's bytes
included. A run of one ego needs the whole network only to choose its route; for everything
else (the path, lane plan, junction conflicts, placement) it needs the few junctions the
route passes. So the file is parsed once with expat, keeping only

- the routing graph: normal edges with their lanes' lengths and vehicle classes, and the
  connections between normal edges (``RoutingGraph``: the part of sumolib's API that
  ``sumo.network``'s route search, checks and random routes use);
- where each top-level element (edge, junction, connection, ...) lies in the file's bytes,
  and how it enters the network's routing part (``_routing_kind``);

and ``RoutingGraph.neighbourhood(route)`` writes the route's junctions, the junctions next to
them and everything between into a small ``.net.xml`` that sumolib reads in about a second
(780 of the grid's 30 624 edges for a 54-edge route). Which elements it holds and why is in
``_neighbourhood_ids``. ``RoutingGraph.write_routing_part`` writes the network without its
internal lanes, junction logic and shapes, for randomTrips (``sumo.traffic``).
"""

from __future__ import annotations

import gzip
import re
import tempfile
import xml.parsers.expat
from collections.abc import Iterable
from functools import cache
from pathlib import Path
from xml.sax.saxutils import quoteattr

from sumo_lpv.errors import NetworkError

NEIGHBOURHOOD_RINGS = 2  # junctions: the route's, and those one edge away from them


class RoutingLane:
    """A lane of a normal edge: its length [m] and the vehicle classes it allows (methods
    named as sumolib's, here and below, so that the route search takes either)."""

    __slots__ = ("_allowed", "_length")

    def __init__(self, length: float, allowed: frozenset[str]) -> None:
        self._length, self._allowed = length, allowed

    def getLength(self) -> float:
        return self._length

    def allows(self, vclass: str) -> bool:
        return vclass in self._allowed

    def getPermissions(self) -> frozenset[str]:
        return self._allowed


class RoutingConnection:
    """A connection between two normal edges: its lanes, direction and own permissions."""

    __slots__ = ("_allowed", "_direction", "_from_lane", "_to_lane")

    def __init__(self, from_lane: RoutingLane, to_lane: RoutingLane, direction: str,
                 allowed: frozenset[str]) -> None:
        self._from_lane, self._to_lane = from_lane, to_lane
        self._direction, self._allowed = direction, allowed

    def getDirection(self) -> str:
        return self._direction

    def allows(self, vclass: str) -> bool:
        return (vclass in self._allowed and self._from_lane.allows(vclass)
                and self._to_lane.allows(vclass))


class RoutingEdge:
    """A normal edge: ID, junctions, lanes and its connections to the next edges (in the
    file's order, as sumolib keeps them)."""

    __slots__ = ("_id", "_lanes", "_outgoing", "from_node", "to_node")

    def __init__(self, edge_id: str, from_node: str, to_node: str) -> None:
        self._id, self.from_node, self.to_node = edge_id, from_node, to_node
        self._lanes: list[RoutingLane] = []
        self._outgoing: dict[RoutingEdge, list[RoutingConnection]] = {}

    def getID(self) -> str:
        return self._id

    def getLength(self) -> float:  # sumolib's: the first lane's
        return self._lanes[0].getLength()

    def getLanes(self) -> list[RoutingLane]:
        return self._lanes

    def allows(self, vclass: str) -> bool:
        return any(lane.allows(vclass) for lane in self._lanes)

    def getOutgoing(self) -> dict[RoutingEdge, list[RoutingConnection]]:
        return self._outgoing

    def getAllowedOutgoing(self, vclass: str) -> dict[RoutingEdge, list[RoutingConnection]]:
        allowed = {}
        for edge, conns in self._outgoing.items():
            usable = [c for c in conns if c.allows(vclass)]
            if usable:
                allowed[edge] = usable
        return allowed


class RoutingGraph:
    """The normal edges of a network file and what lies where in it (``read_net_file``)."""

    def __init__(self, path: Path, data: bytes, head: bytes, edges: dict[str, RoutingEdge],
                 spans: dict[str, list[tuple[int, int]]], shared: list[tuple[int, int]],
                 routing: list[tuple[int, int, RoutingKind]]) -> None:
        self.path, self._data, self._head = path, data, head
        self._edges = edges
        self._spans = spans  # element key (see _key) -> byte ranges in ``data``
        self._shared = shared  # byte ranges every neighbourhood holds (location, types)
        self._routing = routing  # the routing part's elements: byte range, how (_routing_kind)
        self._at_node: dict[str, list[RoutingEdge]] = {}
        for edge in edges.values():
            for node in {edge.from_node, edge.to_node}:
                self._at_node.setdefault(node, []).append(edge)

    def hasEdge(self, edge_id: str) -> bool:
        return edge_id in self._edges

    def getEdge(self, edge_id: str) -> RoutingEdge:
        return self._edges[edge_id]

    def getEdges(self, withInternal: bool = False) -> list[RoutingEdge]:
        """The normal edges (the only ones held), in the file's order."""
        return list(self._edges.values())

    def lane_length(self) -> float:
        """Total length [m] of the lanes of the normal edges."""
        return sum(lane.getLength() for edge in self._edges.values() for lane in edge.getLanes())

    def neighbourhood(self, route: Iterable[str]):
        """The sumolib network (internal lanes included) of the junctions around ``route``
        (edge IDs of this graph) and the edges between them."""
        from sumo_lpv.sumo.network import parse_net

        keys = self._neighbourhood_ids(route)
        parts = [self._head, *(self._data[a:b] for a, b in self._shared)]
        parts += [self._data[a:b] for key in keys for a, b in self._spans.get(key, ())]
        with tempfile.TemporaryDirectory(prefix="sumo-lpv-net-") as folder:
            cut = Path(folder) / "neighbourhood.net.xml"
            cut.write_bytes(b"".join(parts) + b"\n</net>\n")
            return parse_net(cut, self.path)

    def routable(self, trips: Iterable[tuple[str, str]], vclass: str) -> list[bool]:
        """For each (first edge, last edge) of ``trips``: whether a ``vclass`` vehicle can
        drive from the one to the other (over the connections that allow it). One
        breadth-first search per strongly connected component that trips start in: few."""
        import numpy as np
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import breadth_first_order, connected_components

        index = {edge_id: i for i, edge_id in enumerate(self._edges)}
        origins, targets = [], []
        for i, edge in enumerate(self._edges.values()):
            for successor in edge.getAllowedOutgoing(vclass):
                origins.append(i)
                targets.append(index[successor.getID()])
        n = len(index)
        graph = csr_matrix((np.ones(len(origins)), (origins, targets)), shape=(n, n))
        _, component = connected_components(graph, directed=True, connection="strong")
        reach: dict[int, np.ndarray] = {}
        out = []
        for first, last in trips:
            a, b = index.get(first), index.get(last)
            if a is None or b is None:
                out.append(False)
                continue
            if component[a] not in reach:
                mask = np.zeros(n, dtype=bool)
                mask[breadth_first_order(graph, a, return_predecessors=False)] = True
                reach[component[a]] = mask
            out.append(bool(reach[component[a]][b]))
        return out

    def write_routing_part(self, target: Path) -> None:
        """Write to ``target`` the network as randomTrips reads it: every element but the
        internal edges (and the connections from them), the internal junctions and the
        junctions' logic; connections without their ``via`` lanes, junctions without their
        shapes and internal lanes (``_routing_kind``); a quarter of a city's bytes. A valid
        network without internal links: randomTrips draws, and with duarouter validates, the
        same trips on it as on the whole file (tested); duarouter's routes on it are not
        all the same (without the internal lanes' lengths it chooses otherwise between
        routes of about equal length)."""
        with target.open("wb") as out:
            out.write(self._head)
            for start, end, kind in self._routing:
                element = self._data[start:end]
                if isinstance(kind, dict):
                    element = _junction_tag(kind) + b"\n\n    "
                elif kind == _CONNECTION:
                    element = _VIA.sub(b"", element)
                out.write(element)
            out.write(b"\n</net>\n")

    def _neighbourhood_ids(self, route: Iterable[str]) -> list[str]:
        """Keys of the elements around ``route``, in the file's order.

        Full junctions (element, internal lanes, connections): the route's, and the junctions
        ``NEIGHBOURHOOD_RINGS - 1`` edges away. Edges: every normal edge at a full junction
        (a foe's incoming lane and the lanes feeding it are watched at the route's junctions;
        an edge's bidirectional twin and opposite lanes are at the same junctions), and the
        junction elements at their far ends. Connections: between edges both held."""
        nodes: set[str] = set()
        for edge_id in route:
            edge = self._edges[edge_id]
            nodes |= {edge.from_node, edge.to_node}
        edges: dict[str, RoutingEdge] = {}
        for ring in range(NEIGHBOURHOOD_RINGS):
            around = {e.getID(): e for node in nodes for e in self._at_node.get(node, ())}
            edges.update(around)
            if ring < NEIGHBOURHOOD_RINGS - 1:
                nodes |= {n for e in around.values() for n in (e.from_node, e.to_node)}
        ends = {n for e in edges.values() for n in (e.from_node, e.to_node)}
        held = set(edges) | {f"j:{n}" for n in ends} | {f"i:{n}" for n in nodes}
        return [key for key in self._spans if _wanted(key, held)]


RoutingKind = dict[str, str] | str  # _VERBATIM, _CONNECTION or a junction's attributes
_VERBATIM, _CONNECTION = "=", "c"
_VIA = re.compile(rb"""\svia\s*=\s*(?:"[^"]*"|'[^']*')""")
_JUNCTION_LEFT_OUT = frozenset({"shape", "intLanes"})  # sumolib wants intLanes: written ""


def _routing_kind(name: str, attrs: dict[str, str], walkable: set[str]) -> RoutingKind | None:
    """How a top-level element enters the routing part: verbatim, a connection (its ``via``
    dropped), a normal junction (its attributes, rewritten as an empty element), or not
    (None: internal edges, connections from them, internal junctions). ``walkable``: the
    crossings and walking areas seen so far, edges that stay (sumolib and duarouter know
    them; SUMO writes edges before the connections that name them)."""
    if name == "edge" and attrs.get("function") == "internal":
        return None
    if name == "edge" and attrs.get("function") in ("crossing", "walkingarea"):
        walkable.add(attrs["id"])
    if name == "connection":
        origin = attrs["from"]
        return None if origin[0] == ":" and origin not in walkable else _CONNECTION
    if name == "junction":
        if attrs.get("type") == "internal":
            return None
        return {k: v for k, v in attrs.items() if k not in _JUNCTION_LEFT_OUT}
    return _VERBATIM


def _junction_tag(attrs: dict[str, str]) -> bytes:
    fields = "".join(f" {k}={quoteattr(v)}" for k, v in attrs.items())
    return f'<junction{fields} intLanes=""/>'.encode()


def _wanted(key: str, held: set[str]) -> bool:
    if key.startswith("c:"):
        origin, target = key[2:].split(" ", 1)
        return _edge_key(origin) in held and _edge_key(target) in held
    return key in held


def _edge_key(edge_id: str) -> str:
    """The key of a normal edge (its ID) or of an internal one (its junction's lanes)."""
    return f"i:{edge_id[1:edge_id.rfind('_')]}" if edge_id.startswith(":") else edge_id


@cache
def read_net_file(path: Path) -> RoutingGraph:
    """The routing graph of the network file ``path`` (``.net.xml`` or gzipped); cached per
    path. NetworkError when it cannot be read or has no edges."""
    try:
        data = path.read_bytes()
        if data[:2] == b"\x1f\x8b":
            data = gzip.decompress(data)
        graph = _Reader(path, data).graph()
    except (OSError, EOFError, xml.parsers.expat.ExpatError, ValueError, KeyError,
            IndexError) as exc:
        raise NetworkError(f"{path}: key 'network': cannot read the SUMO network "
                           f"({type(exc).__name__}: {str(exc).splitlines()[0][:120]})") from None
    if not graph.getEdges():
        raise NetworkError(f"{path}: key 'network': the network has no edges")
    return graph


class _Reader:
    """expat over the file's bytes: the routing graph and each top-level element's bytes."""

    def __init__(self, path: Path, data: bytes) -> None:
        self._path, self._data = path, data
        self._parser = xml.parsers.expat.ParserCreate()
        self._parser.StartElementHandler = self._start
        self._parser.EndElementHandler = self._end
        self._depth = 0
        self._key = ""  # of the top-level element being read
        self._first = -1  # byte where the first top-level element starts
        self._starts: list[tuple[str, int]] = []  # top-level elements: key, first byte
        self._kinds: list[RoutingKind | None] = []  # and how each enters the routing part
        self._walkable: set[str] = set()
        self._close = len(data)  # byte where </net> starts
        self._edges: dict[str, RoutingEdge] = {}
        self._edge: RoutingEdge | None = None
        self._connections: list[tuple[str, str, int, int, str, frozenset[str]]] = []
        self._permissions: dict[tuple[str | None, str | None], frozenset[str]] = {}

    def graph(self) -> RoutingGraph:
        self._parser.Parse(self._data, True)
        if self._first < 0:
            raise ValueError("no <net> elements")
        for origin, target, from_lane, to_lane, direction, allowed in self._connections:
            a, b = self._edges[origin], self._edges[target]
            conn = RoutingConnection(a.getLanes()[from_lane], b.getLanes()[to_lane], direction,
                                     allowed)
            a.getOutgoing().setdefault(b, []).append(conn)
        spans: dict[str, list[tuple[int, int]]] = {}
        shared = []
        routing = []
        ends = [start for _, start in self._starts[1:]] + [self._close]
        for (key, start), end, kind in zip(self._starts, ends, self._kinds, strict=True):
            if key == "shared":
                shared.append((start, end))
            elif key:
                spans.setdefault(key, []).append((start, end))
            if kind is not None:
                routing.append((start, end, kind))
        return RoutingGraph(self._path, self._data, self._data[:self._first], self._edges,
                            spans, shared, routing)

    def _allowed(self, attrs: dict[str, str]) -> frozenset[str]:
        from sumolib.net.lane import get_allowed

        key = (attrs.get("allow"), attrs.get("disallow"))
        if key not in self._permissions:
            self._permissions[key] = frozenset(get_allowed(*key))
        return self._permissions[key]

    def _start(self, name: str, attrs: dict[str, str]) -> None:
        self._depth += 1
        if self._depth == 2:
            if self._first < 0:
                self._first = self._parser.CurrentByteIndex
            self._key = _key(name, attrs)
            self._starts.append((self._key, self._parser.CurrentByteIndex))
            self._kinds.append(_routing_kind(name, attrs, self._walkable))
            if name == "edge" and not attrs.get("function"):
                self._edge = RoutingEdge(attrs["id"], attrs["from"], attrs["to"])
                self._edges[attrs["id"]] = self._edge
            elif name == "connection" and attrs["from"][0] != ":" and attrs["to"][0] != ":":
                self._connections.append((attrs["from"], attrs["to"], int(attrs["fromLane"]),
                                          int(attrs["toLane"]), attrs["dir"],
                                          self._allowed(attrs)))
        elif self._depth == 3 and name == "lane" and self._edge is not None:
            self._edge.getLanes().append(RoutingLane(float(attrs["length"]),
                                                     self._allowed(attrs)))

    def _end(self, name: str) -> None:
        if self._depth == 2:
            self._edge = None
        elif self._depth == 1:
            self._close = self._parser.CurrentByteIndex
        self._depth -= 1


def _key(name: str, attrs: dict[str, str]) -> str:
    """What a top-level element is kept as: a normal edge by its ID, a junction's internal
    lanes as ``i:<junction>``, a junction as ``j:<id>``, a connection as ``c:<from> <to>``,
    locations and edge types as ``shared``; "" for what a neighbourhood leaves out (traffic
    light programs, which sumolib does not read by default, roundabouts, prohibitions)."""
    if name == "edge":
        return _edge_key(attrs["id"]) if attrs.get("function") else attrs["id"]
    if name == "junction":
        return f"j:{attrs['id']}"
    if name == "connection":
        return f"c:{attrs['from']} {attrs['to']}"
    return "shared" if name in ("location", "type") else ""
