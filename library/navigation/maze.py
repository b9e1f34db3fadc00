"""Solving a maze: the string of Ariadne and back tracking (§7.1.2–7.1.3, Algorithms 7.1–7.2).

A maze is a graph: node → [(neighbour, length [m]), …] for back tracking, node → [neighbour, …]
for the string of Ariadne. Both walk the maze physically, so both report the sequence of nodes
the robot drives through (`moves`) besides the path they find.

String of Ariadne (Algorithm 7.1). Each node lists its neighbours counter-clockwise as seen
from above (a planar embedding); arriving from p, the exits are tried from the one following p
in that order, which is the rightmost exit, towards the left. The robot lays string behind it
and takes the first exit without string; with none left it turns back and follows the string
to the previous junction. The string it walks back along stays on the floor as the mark "there
is a string at this exit", while the string in hand, the stack of passages from the entrance,
shrinks. Choice where the book is silent: reaching a junction that already has string on the
floor (a cycle) counts as a dead end, so the robot turns back at once. At the goal it turns,
rolls the string up and follows it to the entrance. On a tree maze the string is then the only
simple path entrance → goal; with the goal unreachable the robot is back at the entrance with
an empty string.

Back tracking (Algorithm 7.2) with the markers nil, free, visited, occupied on every adjacency
entry. The printed pseudo-code tests the arrival edge's marker where it means the outgoing ones
and has unreachable branches (ERRATUM Alg 7.2); implemented instead as an iterative depth-first
search on a stack: on arrival the node's nil edges become free; the first free edge in
adjacency order is taken; if it leads to a node already seen both its entries become occupied
(the robot drives there and back, a cycle closed), otherwise both become visited, the node is
pushed and w grows by the length; with no free edge left the arrival edge becomes occupied, the
node is popped and w shrinks by the length.

>>> maze = {"a": [("b", 2.0)], "b": [("a", 2.0), ("c", 1.0), ("d", 3.0)], "c": [("b", 1.0)],
...         "d": [("b", 3.0)]}
>>> result = backtrack(maze, "a", "d")
>>> result.path, result.length, result.moves
(['a', 'b', 'd'], 5.0, ['a', 'b', 'c', 'b', 'd'])
>>> ariadne({"a": ["b"], "b": ["a", "c", "d"], "c": ["b"], "d": ["b"]}, "a", "d").moves
['a', 'b', 'c', 'b', 'd', 'b', 'a']
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum


class Marker(StrEnum):
    """State of one adjacency entry during back tracking."""

    NIL = "nil"
    FREE = "free"
    VISITED = "visited"
    OCCUPIED = "occupied"


@dataclass(frozen=True)
class BacktrackResult:
    """Outcome of back tracking.

    Attributes:
        path: the nodes entrance → goal on the stack when the goal was reached, or None.
        length: w, the length of that path [m], or None.
        moves: every node the robot drove to, in order, starting at the entrance.
        markers: the final marker of every adjacency entry (node, neighbour).
    """

    path: list[Hashable] | None
    length: float | None
    moves: list[Hashable]
    markers: dict[tuple[Hashable, Hashable], Marker]


@dataclass(frozen=True)
class AriadneResult:
    """Outcome of the string of Ariadne.

    Attributes:
        string: the nodes entrance → goal along the string when the goal was found, or None.
        moves: every node the robot drove to, in order, ending back at the entrance.
    """

    string: list[Hashable] | None
    moves: list[Hashable]


def backtrack(adjacency: Mapping[Hashable, Sequence[tuple[Hashable, float]]],
              entrance: Hashable, goal: Hashable) -> BacktrackResult:
    """Search a maze depth-first with the markers of Algorithm 7.2 (corrected).

    Args:
        adjacency: node → [(neighbour, edge length [m]), …]; the order is the preference.
        entrance: the node a where the robot starts.
        goal: the node Z.

    Returns:
        the path and its length w, the robot's moves and the markers.

    >>> backtrack({"a": [("b", 1.0)], "b": [("a", 1.0)], "z": []}, "a", "z").moves
    ['a', 'b', 'a']
    """
    markers = {(node, neighbour): Marker.NIL
               for node, edges in adjacency.items() for neighbour, _ in edges}
    lengths = {(node, neighbour): float(length)
               for node, edges in adjacency.items() for neighbour, length in edges}

    def mark(node: Hashable, neighbour: Hashable, marker: Marker) -> None:
        markers[node, neighbour] = marker
        if (neighbour, node) in markers:
            markers[neighbour, node] = marker

    stack, seen, moves = [entrance], {entrance}, [entrance]
    w = 0.0
    while stack[-1] != goal:
        node = stack[-1]
        edges = adjacency.get(node, ())
        for neighbour, _ in edges:
            if markers[node, neighbour] is Marker.NIL:
                markers[node, neighbour] = Marker.FREE
        choice = next((n for n, _ in edges if markers[node, n] is Marker.FREE), None)
        if choice is not None and choice in seen:
            mark(node, choice, Marker.OCCUPIED)
            moves += [choice, node]
        elif choice is not None:
            mark(node, choice, Marker.VISITED)
            seen.add(choice)
            stack.append(choice)
            moves.append(choice)
            w += lengths[node, choice]
        elif len(stack) == 1:
            return BacktrackResult(None, None, moves, markers)
        else:
            back = stack[-2]
            mark(node, back, Marker.OCCUPIED)
            stack.pop()
            moves.append(back)
            w -= lengths[back, node]
    return BacktrackResult(list(stack), w, moves, markers)


def ariadne(adjacency: Mapping[Hashable, Sequence[Hashable]], entrance: Hashable,
            goal: Hashable) -> AriadneResult:
    """Walk a maze with the string of Ariadne (Algorithm 7.1).

    Args:
        adjacency: node → neighbours in counter-clockwise order as seen from above.
        entrance: where the robot enters and returns to.
        goal: the node to find.

    Returns:
        the string entrance → goal (None if the goal is unreachable) and the robot's moves.

    >>> ariadne({"a": ["b"], "b": ["a"], "z": []}, "a", "z")
    AriadneResult(string=None, moves=['a', 'b', 'a'])
    """
    strung: set[frozenset[Hashable]] = set()
    string, moves = [entrance], [entrance]
    visited = {entrance}
    arrived_from: Hashable | None = None
    while string[-1] != goal:
        node = string[-1]
        exits = list(adjacency.get(node, ()))
        if arrived_from in exits:
            turn = exits.index(arrived_from)
            exits = exits[turn + 1:] + exits[:turn]
        choice = next((e for e in exits if frozenset((node, e)) not in strung), None)
        if choice is not None:
            strung.add(frozenset((node, choice)))
            if choice in visited:
                # string already on the floor there: a cycle, so turn back at once
                moves += [choice, node]
                arrived_from = choice
                continue
            visited.add(choice)
            string.append(choice)
            moves.append(choice)
            arrived_from = node
        elif len(string) == 1:
            return AriadneResult(None, moves)
        else:
            arrived_from = string.pop()
            moves.append(string[-1])
    moves += string[-2::-1]
    return AriadneResult(string, moves)
