"""A small document model rendered both as Markdown and as self-contained HTML (figures inline as
base64 PNG, or as interactive plotly plots given for them), so report.md and report.html always
say the same thing."""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Heading:
    level: int
    text: str


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Bullets:
    items: tuple[str, ...]


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Image:
    """A PNG figure: ``name`` is its file under figures/, ``png`` its bytes."""

    name: str
    png: bytes
    caption: str


Block = Heading | Paragraph | Bullets | Table | Image


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def to_markdown(blocks: Sequence[Block], figure_dir: str = "figures") -> str:
    out: list[str] = []
    for block in blocks:
        if isinstance(block, Heading):
            out.append(f"{'#' * block.level} {block.text}")
        elif isinstance(block, Paragraph):
            out.append(block.text)
        elif isinstance(block, Bullets):
            out.append("\n".join(f"- {item}" for item in block.items))
        elif isinstance(block, Table):
            lines = [
                "| " + " | ".join(_md_cell(h) for h in block.header) + " |",
                "|" + "|".join("---" for _ in block.header) + "|",
            ]
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in block.rows]
            out.append("\n".join(lines))
        else:
            out.append(f"![{block.caption}]({figure_dir}/{block.name})\n\n*{block.caption}*")
    return "\n\n".join(out) + "\n"


STYLE = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.4}
table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}td,th{border:1px solid #bbb;padding:2px 6px}
th{background:#eee}td{text-align:right}td:first-child,td:nth-child(2){text-align:left}
figure{margin:1em 0}img{max-width:100%}figcaption{font-style:italic;font-size:0.9em}"""


def to_html(
    blocks: Sequence[Block],
    title: str,
    plots: Mapping[str, str] | None = None,
    script: str = "",
    links: Sequence[tuple[str, str]] = (),
    links_text: str = "",
) -> str:
    """The page of ``blocks``. An Image named in ``plots`` is drawn by the plot's HTML instead of
    its PNG (``script``, loaded in the head, is the plotting library); ``links`` (text, address)
    follow the first list, introduced by ``links_text``."""
    plots = plots or {}
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{STYLE}</style>"
        + (f"<script>{script}</script>" if script else "")
        + "</head><body>",
    ]
    pending_links = bool(links)
    for block in blocks:
        if isinstance(block, Heading):
            out.append(f"<h{block.level}>{html.escape(block.text)}</h{block.level}>")
        elif isinstance(block, Paragraph):
            out.append(f"<p>{html.escape(block.text)}</p>")
        elif isinstance(block, Bullets):
            out.append("<ul>" + "".join(f"<li>{html.escape(i)}</li>" for i in block.items) + "</ul>")
            if pending_links:
                anchors = " · ".join(
                    f'<a href="{html.escape(href)}">{html.escape(text)}</a>' for text, href in links
                )
                out.append(f'<p class="links">{html.escape(links_text)} {anchors}</p>')
                pending_links = False
        elif isinstance(block, Table):
            head = "".join(f"<th>{html.escape(h)}</th>" for h in block.header)
            rows = "".join(
                "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in block.rows
            )
            out.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif block.name in plots:
            out.append(
                f'<figure class="plot">{plots[block.name]}'
                f"<figcaption>{html.escape(block.caption)}</figcaption></figure>"
            )
        else:
            data = base64.b64encode(block.png).decode("ascii")
            out.append(
                f'<figure><img alt="{html.escape(block.caption)}" src="data:image/png;base64,{data}">'
                f"<figcaption>{html.escape(block.caption)}</figcaption></figure>"
            )
    out.append("</body></html>")
    return "\n".join(out) + "\n"
