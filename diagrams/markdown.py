"""Markdown tables as ffsm writes them (the report, the study analyses, the scenario-fields
page): one function for the cells and one for the tables, so that every table has a separator
row as wide as its header and every cell is escaped the same way."""


def cell(value) -> str:
    """One table cell: ``str(value)`` with ``|`` escaped (``\\|``, also inside code spans, as
    GitHub and markdown-it read tables) and line breaks folded into spaces (a line break ends
    the row). An already escaped ``\\|`` is kept as it is."""
    text = " ".join(str(value).split())
    return text.replace("\\|", "|").replace("|", "\\|")


def row(cells) -> str:
    """One table row of ``cells`` (each escaped by ``cell``)."""
    return "| " + " | ".join(cell(c) for c in cells) + " |"


def table(header, rows) -> list[str]:
    """The lines of a table: the header, a separator of as many columns, then each row. A row
    of another width than the header raises ValueError (it would not render as a table row)."""
    header = list(header)
    lines = [row(header), "|" + "---|" * len(header)]
    for r in rows:
        r = list(r)
        if len(r) != len(header):
            raise ValueError(f"a table row has {len(r)} cells, its header {len(header)}: {r}")
        lines.append(row(r))
    return lines


def broken_tables(text: str) -> list[tuple[int, str]]:
    """The lines of ``text`` that look like a table row (``|``-separated cells between a
    leading and a trailing ``|``) but do not render as a table (markdown-it-py, CommonMark
    with GitHub's tables, as the report's HTML and the site read them): (1-based line, line).
    A table whose separator row is narrower than its header, or whose header has an unescaped
    ``|`` more than its separator, renders as such a paragraph."""
    from markdown_it import MarkdownIt  # only here: writing a table needs no parser

    lines = text.splitlines()
    bad = []
    for tok in MarkdownIt("commonmark").enable("table").parse(text):
        if tok.type == "paragraph_open" and tok.map:
            for i in range(*tok.map):
                s = lines[i].strip()
                if len(s) > 2 and s.startswith("|") and s.endswith("|") and s.count("|") >= 3:
                    bad.append((i + 1, lines[i]))
    return bad
