"""The legend of the activity graph: every mark the drawing uses, in plain words.

One table node: only the marks drawn appear, each edge as a short line in its colour and dash,
each kind of node as a cell in its fill, so the legend stays small beside a small network and
never names a Graphviz shape.
"""

from __future__ import annotations

# Colours match the drawing's styles; the line glyphs imitate its dashes and arrow heads.
EDGE_MARKS = {
    "stimulation": ("#2e7d32", "━━━▶", "stimulates (raises ι)"),
    "inhibition": ("#c62828", "╍╍╍┫", "inhibits (lowers ι)"),
    "transfer": ("#1565c0", "━━━➤", "hands on activity (fusion channel, group)"),
    "data": ("#757575", "┄┄┄&gt;", "passes a value"),
    "output": ("#616161", "───▶", "sets a network output"),
}
NODE_MARKS = {
    "behaviour": ("#fff8e1", "name", "behaviour"),
    "skill": ("#e8f5e9", "name<br/>skill: S", "skill behaviour: library skill S"),
    "fusion": ("#e3f2fd", "name<br/>mode<br/>n channels",
               "fusion behaviour (hexagon): its channels' arrows meet in one point"),
    "group": ("#f3e5f5", "name", "behaviour group: its members in the dashed frame"),
    "input": ("#eceff1", "go", "activity input (oval)"),
    "interface": ("#eceff1", "a | b", "the network's inputs (top), outputs (bottom)"),
    "module": ("#f5f5f5", "name<br/>S", "sensing or actuation module: library skill S"),
}
# Each note with the mark it explains; a note with a mark is shown only when the mark is drawn.
NOTES = (("constant", "▲ constantly stimulated (stimulation: 1)"),
         ("layered", "a dotted frame: one degree of freedom, its fusion and ungrouped behaviours;"),
         ("layered", "a row holds one degree of freedom's behaviours of one level;"),
         ("layered", "an inhibition points up to the level it suppresses"),
         ("delayed", "delay 1: reads the value of the previous cycle"),
         ("merged", "×n: n values (or group members' edges) drawn as one arrow"),
         ("", "in the SVG, hover a node for the file and line it is written at"))


def legend(edges: list[str], nodes: list[str], marks: set[str]) -> list[str]:
    """DOT lines of the legend node for the edge and node kinds and the `NOTES` marks drawn."""
    rows = ['<tr><td colspan="2"><b>legend</b></td></tr>']
    for kind in edges:
        colour, line, meaning = EDGE_MARKS[kind]
        rows.append(f'<tr><td><font color="{colour}">{line}</font></td>'
                    f'<td align="left">{meaning}</td></tr>')
    for kind in nodes:
        fill, sample, meaning = NODE_MARKS[kind]
        rows.append(f'<tr><td bgcolor="{fill}" border="1">{sample}</td>'
                    f'<td align="left">{meaning}</td></tr>')
    for mark, note in NOTES:
        if not mark or mark in marks:
            rows.append(f'<tr><td colspan="2" align="left">{note}</td></tr>')
    table = ('<table border="0" cellborder="0" cellspacing="2" cellpadding="2" '
             'color="#bdbdbd">' + "".join(rows) + "</table>")
    return [f'  legend [shape=box, style=rounded, color="#bdbdbd", fontsize=9, '
            f'label=<{table}>];']
