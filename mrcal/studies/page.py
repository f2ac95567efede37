"""The study page: study.html, self-contained (figures embedded), linking every point's report
and folder."""

import base64
import datetime
import html

from mrcal import __version__
from mrcal.io.output import write_text
from mrcal.studies.figures import flat_maps
from mrcal.studies.table import peak_force

_STYLE = ("body{font-family:sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem}"
          "table{border-collapse:collapse;font-size:.85rem}td,th{border:1px solid #ccc;"
          "padding:.2rem .45rem;text-align:right}th{background:#f3f3f3}img{max-width:100%}"
          ".failed{background:#fde8e8}")


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _points_table(rows, keys, role, out):
    head = ["point", *keys]
    if role:
        head += [f"{role} peak orbit [µm]", "at [rad/s]", "peak force max(B1, B2) [N]"]
    head += ["wall time [s]", "status", "report"]
    lines = ["<table><thead><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head)
             + "</tr></thead><tbody>"]
    for row in sorted(rows, key=lambda r: r["point"]):
        cells = [row["point"], *(row.get(k) for k in keys)]
        if role:
            amplitude = row.get(f"{role}.peak_amplitude_m")
            cells += [None if amplitude is None else amplitude * 1e6,
                      row.get(f"{role}.peak_amplitude_speed_rad_per_s"), peak_force(row, role)]
        cells += [row.get("wall_time_s"), row.get("status")]
        body = "".join(f"<td>{html.escape(_cell(c))}</td>" for c in cells)
        folder = f"points/{row['point']}"
        link = (f'<a href="{folder}/report.html">report</a> · <a href="{folder}/">folder</a>'
                if (out / folder / "report.html").exists() else f'<a href="{folder}/">folder</a>')
        error = (f'<tr class="failed"><td colspan="{len(head)}" style="text-align:left">'
                 f"{html.escape(row.get('error', ''))}</td></tr>" if row.get("error") else "")
        css = ' class="failed"' if row.get("status") != "done" else ""
        lines.append(f"<tr{css}>{body}<td>{link}</td></tr>{error}")
    lines.append("</tbody></table>")
    return "\n".join(lines)


def _figure(path, caption):
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


CAPTIONS = {"study_map.png": "Peak orbit radius and peak transmitted force over the first two "
                             "varied keys (one square per point).",
            "study_pareto.png": "Peak orbit radius against peak transmitted force; the red line "
                                "joins the points no other point beats in both."}


def _flat_note(quantity, role):
    return (f'<p class="failed">Every point gives the same {html.escape(quantity)} of case '
            f"<code>{html.escape(role)}</code>: the keys varied do not act on it (the controlled "
            "case follows <code>current.control_currents_A</code>, not "
            "<code>current.high_A</code>; <code>current.cases</code> in the base chooses the "
            "cases run).</p>")


def write_page(out, info, rows, keys, role, figures):
    """Write ``out/study.html``; returns its path."""
    stamp = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    done = sum(r.get("status") == "done" for r in rows)
    failed = len(rows) - done
    upstream = "".join(
        f"<li><code>{html.escape(key)}</code>: {html.escape(u.get('status', '?'))}"
        + (f", X1 = {u['X1_A_per_T']:.4g} A/T, X2 = {u['X2_A_per_T_m']:.4g} A/(T m)"
           if "X1_A_per_T" in u else "")
        + (f" — <a href='upstream/{html.escape(key)}/'>folder</a>" if u.get("folder") else "")
        + (f" — {html.escape(u['error'])}" if u.get("error") else "") + "</li>"
        for key, u in info.get("upstream", {}).items())
    parts = [f"<h1>mrcal parameter study</h1><p>mrcal {__version__}, written {stamp}. Study "
             f"file <code>{html.escape(str(info.get('study_file')))}</code>, "
             f"{len(rows)} points ({done} done, {failed} failed) on "
             f"{html.escape(str(info.get('executor')))}"
             + (", <strong>quick mode</strong>" if info.get("quick") else "") + ". Varied: "
             + ", ".join(f"<code>{html.escape(k)}</code>" for k in keys)
             + ". Data: <a href='study.csv'>study.csv</a>, <a href='study.json'>study.json</a>."
             "</p>",
             f"<h2>Calibrations</h2><p>{html.escape(str(info.get('calibration')))}</p>"
             f"<ul>{upstream}</ul>"]
    if role:
        parts.append(f"<h2>Figures</h2><p>Case shown: <code>{html.escape(role)}</code>.</p>")
        parts += [_flat_note(name, role) for name in flat_maps(rows, role)]
    parts += [_figure(out / name, CAPTIONS.get(name, name)) for name in figures
              if (out / name).exists()]
    parts += ["<h2>Points</h2>", _points_table(rows, keys, role, out)]
    text = ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>mrcal study"
            f"</title><style>{_STYLE}</style></head><body>\n" + "\n".join(parts)
            + "\n</body></html>\n")
    return write_text(out / "study.html", text)
