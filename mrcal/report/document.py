"""A tiny document model rendered twice: Markdown (figures linked) and self-contained HTML.

The report is a list of blocks; keeping the content apart from the two renderers means the
Markdown and the HTML always say the same thing. The HTML embeds every figure as a data URI and
its style sheet inline, so that it opens anywhere with no other file beside it and makes no
request off the page.

Headings and figures with an ``anchor`` get an ``id``; a :class:`Contents` block lists the
anchored headings. A :class:`Finding` is styled by the verdict its sentence states ("holds",
"does not hold", "cannot be assessed", "marginal"), with a colour, a symbol and a class, so that
it reads in greyscale too.
"""

import base64
import dataclasses
import html
import os
import re
from pathlib import Path


@dataclasses.dataclass(frozen=True)
class Heading:
    text: str
    level: int = 2
    anchor: str = ""


@dataclasses.dataclass(frozen=True)
class Paragraph:
    text: str


@dataclasses.dataclass(frozen=True)
class Table:
    header: tuple
    rows: tuple


@dataclasses.dataclass(frozen=True)
class Figure:
    path: Path
    caption: str
    anchor: str = ""


@dataclasses.dataclass(frozen=True)
class Contents:
    """Placeholder for the table of contents: the anchored headings of the document."""


@dataclasses.dataclass(frozen=True)
class Finding:
    """One finding sentence; ``target`` is the anchor of the figure that shows it."""

    text: str
    target: str = ""


@dataclasses.dataclass(frozen=True)
class Links:
    """A list of ``(label, relative path)`` links to files of the run."""

    items: tuple


@dataclasses.dataclass(frozen=True)
class Details:
    """A collapsible section (HTML ``<details>``): ``summary`` and its blocks."""

    summary: str
    blocks: tuple


# Verdict phrases with their CSS class and symbol, worst first.
VERDICTS = (("does not hold", "verdict-fails", "✘"), ("cannot be assessed", "verdict-unknown", "?"),
            ("marginal", "verdict-marginal", "≈"), ("holds", "verdict-holds", "✔"))


def verdict(text):
    """``(css class, symbol)`` of the worst verdict phrase in ``text``, or ``(None, "")``.

    A sentence may state two verdicts ("... holds ... but ... does not hold"); it is marked by the
    worst: does not hold, then cannot be assessed, then marginal, then holds.
    """
    plain = text.replace("**", "")
    for phrase, css, symbol in VERDICTS:
        if phrase in plain:
            return css, symbol
    return None, ""


def _mark_verdicts(rendered):
    """Give each bold verdict phrase of rendered HTML its class and symbol."""
    for phrase, css, symbol in VERDICTS:
        rendered = rendered.replace(f"<strong>{phrase}</strong>",
                                    f'<strong class="{css}">{symbol} {phrase}</strong>')
    return rendered


def _headings(blocks):
    for block in blocks:
        if isinstance(block, Heading) and block.anchor:
            yield block
        elif isinstance(block, Details):
            yield from _headings(block.blocks)


# --------------------------------------------------------------------------- Markdown


def to_markdown(blocks, base):
    """Markdown text; figure and file paths are made relative to the folder ``base``."""
    return "\n\n".join(_markdown_parts(blocks, blocks, base)) + "\n"


def _markdown_parts(blocks, document, base):
    parts = []
    for block in blocks:
        if isinstance(block, Heading):
            anchor = f'<a id="{block.anchor}"></a>\n\n' if block.anchor else ""
            parts.append(anchor + "#" * block.level + " " + block.text)
        elif isinstance(block, Paragraph):
            parts.append(block.text)
        elif isinstance(block, Table):
            parts.append(_markdown_table(block))
        elif isinstance(block, Figure):
            rel = Path(os.path.relpath(block.path, base)).as_posix()
            anchor = f'<a id="{block.anchor}"></a>' if block.anchor else ""
            parts.append(f"{anchor}![{block.caption}]({rel})\n\n*{block.caption}*")
        elif isinstance(block, Contents):
            parts.append("\n".join("  " * (h.level - 2) + f"- [{h.text}](#{h.anchor})"
                                   for h in _headings(document) if h.level >= 2))
        elif isinstance(block, Finding):
            _, symbol = verdict(block.text)
            link = f" ([figure](#{block.target}))" if block.target else ""
            parts.append(" ".join(filter(None, ("-", symbol, block.text + link))))
        elif isinstance(block, Links):
            parts.append("\n".join(f"- [{label}]({href})" for label, href in block.items))
        elif isinstance(block, Details):
            parts.append(f"<details><summary>{block.summary}</summary>\n\n"
                         + "\n\n".join(_markdown_parts(block.blocks, document, base))
                         + "\n\n</details>")
    return parts


def _markdown_table(table):
    cells = [list(map(str, table.header))] + [list(map(str, row)) for row in table.rows]
    lines = ["| " + " | ".join(cells[0]) + " |", "|" + "---|" * len(cells[0])]
    lines += ["| " + " | ".join(row) + " |" for row in cells[1:]]
    return "\n".join(lines)


# --------------------------------------------------------------------------- HTML

# Colours and symbols both carry the verdict: green/✔, red/✘, amber/? and a left border whose
# style (solid, double, dashed) differs, so the three stay apart in greyscale print.
_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 62rem; margin: 2rem auto; padding: 0 1rem;
       line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 1rem 0; }
th, td { border: 1px solid #bbb; padding: 0.25rem 0.6rem; text-align: left; vertical-align: top; }
th { background: #eee; }
figure { margin: 1.5rem 0; }
img { max-width: 100%; }
figcaption { font-style: italic; color: #555; }
nav.toc { background: #f6f6f6; border: 1px solid #ddd; padding: 0.5rem 1rem; }
nav.toc ul { margin: 0.2rem 0; }
ul.findings { list-style: none; padding-left: 0; }
li.finding { margin: 0.5rem 0; padding: 0.35rem 0.6rem; border-left: 0.4rem solid #999; }
li.finding .symbol { font-weight: bold; font-size: 1.15em; margin-right: 0.4rem; }
li.verdict-holds { border-left: 0.4rem solid #1a7f37; background: #eef8f0; }
li.verdict-holds .symbol { color: #1a7f37; }
li.verdict-fails { border-left: 0.4rem double #b31d28; background: #fbeeee; }
li.verdict-fails .symbol { color: #b31d28; }
li.verdict-unknown { border-left: 0.4rem dashed #9a6700; background: #fbf6e6; }
li.verdict-unknown .symbol { color: #9a6700; }
li.verdict-marginal { border-left: 0.4rem dotted #8250df; background: #f5f0fd; }
li.verdict-marginal .symbol { color: #8250df; }
strong.verdict-marginal { color: #8250df; }
strong.verdict-holds { color: #1a7f37; }
strong.verdict-fails { color: #b31d28; text-decoration: underline; }
strong.verdict-unknown { color: #9a6700; font-style: italic; }
details { margin: 1rem 0; }
summary { cursor: pointer; font-weight: bold; }
.failed { color: #a00; font-weight: bold; }
"""

_LINK = re.compile(r"\[([^\]]+)\]\((#[A-Za-z0-9_-]+)\)")


def _inline(text):
    """Escape text and render `code` spans, **bold** and [links](#anchor) within the page."""
    out, bold = [], False
    for i, piece in enumerate(text.split("`")):
        if i % 2:
            out.append(f"<code>{html.escape(piece)}</code>")
            continue
        for j, sub in enumerate(piece.split("**")):
            if j:
                bold = not bold
                out.append("<strong>" if bold else "</strong>")
            out.append(_LINK.sub(r'<a href="\2">\1</a>', html.escape(sub)))
    if bold:
        out.append("</strong>")
    return "".join(out)


def _id(anchor):
    return f' id="{html.escape(anchor)}"' if anchor else ""


def _html_parts(blocks, document):
    body = []
    for block in blocks:
        if isinstance(block, Heading):
            body.append(f"<h{block.level}{_id(block.anchor)}>{_inline(block.text)}"
                        f"</h{block.level}>")
        elif isinstance(block, Paragraph):
            body.append(f"<p>{_inline(block.text)}</p>")
        elif isinstance(block, Table):
            head = "".join(f"<th>{_inline(str(c))}</th>" for c in block.header)
            rows = "".join(
                "<tr>" + "".join(f"<td>{_inline(str(c))}</td>" for c in row) + "</tr>"
                for row in block.rows
            )
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif isinstance(block, Figure):
            data = base64.b64encode(Path(block.path).read_bytes()).decode("ascii")
            body.append(
                f'<figure{_id(block.anchor)}><img alt="{html.escape(block.caption)}" '
                f'src="data:image/png;base64,{data}"><figcaption>{_inline(block.caption)}'
                "</figcaption></figure>"
            )
        elif isinstance(block, Contents):
            body.append(_html_contents(document))
        elif isinstance(block, Finding):
            css, symbol = verdict(block.text)
            link = (f' <a class="to-figure" href="#{html.escape(block.target)}">→ figure</a>'
                    if block.target else "")
            body.append(f'<li class="finding {css or "verdict-none"}">'
                        f'<span class="symbol" aria-hidden="true">{symbol}</span>'
                        f"{_mark_verdicts(_inline(block.text))}{link}</li>")
        elif isinstance(block, Links):
            items = "".join(f'<li><a href="{html.escape(href)}">{html.escape(label)}</a></li>'
                            for label, href in block.items)
            body.append(f'<ul class="files">{items}</ul>')
        elif isinstance(block, Details):
            body.append(f"<details><summary>{_inline(block.summary)}</summary>"
                        + "\n".join(_html_parts(block.blocks, document)) + "</details>")
    return _group_findings(body)


def _group_findings(body):
    """Wrap runs of finding items into one ``<ul class="findings">``."""
    grouped, run = [], []
    for part in body + [""]:
        if part.startswith('<li class="finding'):
            run.append(part)
            continue
        if run:
            grouped.append('<ul class="findings">' + "".join(run) + "</ul>")
            run = []
        if part:
            grouped.append(part)
    return grouped


def _html_contents(document):
    level = 2
    headings = [h for h in _headings(document) if h.level >= 2]
    out = ['<nav class="toc" id="contents"><strong>Contents</strong><ul>']
    for h in headings:
        while h.level > level:
            out.append("<ul>")
            level += 1
        while h.level < level:
            out.append("</ul>")
            level -= 1
        out.append(f'<li><a href="#{html.escape(h.anchor)}">{_inline(h.text)}</a></li>')
    out.append("</ul>" * (level - 1) + "</nav>")
    return "".join(out)


def to_html(blocks, title):
    """A self-contained HTML page; every figure is embedded as a base64 PNG."""
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>\n"
        + "\n".join(_html_parts(blocks, blocks))
        + "\n</body></html>\n"
    )
