"""Writers of ``eli-vib study``: parameter grids and tolerance statistics."""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import __version__
from eli_vib.analysis.study import (
    PERCENTILES,
    ModeStatistics,
    StudyResult,
    ToleranceSummary,
    column_names,
    is_scaled,
    mode_statistics,
)
from eli_vib.analysis.tracking import THRESHOLD
from eli_vib.report.common import (
    LazyList,
    fmt,
    heading,
    json_chunks,
    render,
    shown_rows,
)

if TYPE_CHECKING:
    from rich.console import Console

TABLE_ROWS = 40
"""A grid of more cases is summarised (first and last cases and the best)."""


def _columns(result: StudyResult) -> list[tuple[str, int]]:
    """(path, column) of each value column: a [*] tolerance has one per support."""
    return [(name, c) for c, name in enumerate(column_names(result.params))]


def _verdict(
    result: StudyResult, i: int
) -> tuple[bool | None, float | None, list[str]]:
    passed = result.case_passed
    if passed is None:
        return None, None, []
    if not result.valid[i]:
        return False, None, ["invalid case"]
    worst = result.worst_margin
    assert worst is not None and result.passed is not None
    w = float(worst[i])
    failed = [n for c, n in enumerate(result.check_names) if not result.passed[i, c]]
    return bool(passed[i]), (None if np.isnan(w) else w), failed


CHUNK_CASES = 10_000
"""Cases made at a time when a grid's JSON or CSV is written."""


def _stable(result: StudyResult, i: int) -> bool | None:
    """Whether case ``i`` stands under its weight (None: invalid, or it falls)."""
    lf = None if result.load_factor is None else float(result.load_factor[i])
    if not result.valid[i] or lf is None or np.isnan(lf):
        return None
    return lf > 1.0


def _case(result: StudyResult, cols: list[tuple[str, int]], i: int) -> dict[str, Any]:
    passed, worst, failed = _verdict(result, i)
    lf = None if result.load_factor is None else float(result.load_factor[i])
    out = {
        "values": {p: float(result.values[i, c]) for p, c in cols},
        "frequency_hz": result.frequency_hz[i] if result.valid[i] else None,
        "load_factor": lf if result.valid[i] and lf is not None and lf == lf else None,
        "stable": _stable(result, i),
        "passed": passed,
        "worst_margin": worst,
        "failed": failed,
    }
    if result.tracked_hz is not None:  # in the base design's mode order
        out["mode_frequency_hz"] = result.tracked_hz[i] if result.valid[i] else None
    return out


def grid_payload(result: StudyResult, source: str) -> dict[str, Any]:
    """The JSON of a parameter study (contract of issue 11).

    ``{"parameters": [{"path", "values"}], "cases": [{"values": {path: v},
    "frequency_hz": [6], "load_factor": x|"inf"|null, "stable": bool|null,
    "passed": bool|null, "worst_margin": m|null, "failed": [names]}],
    "unstable": n}``; ``frequency_hz`` is null for an invalid case, an
    unstable motion is 0 Hz; ``load_factor`` is the multiple of its weight at
    which the case tips over (``stable``: above 1; null without static
    equilibrium).
    ``cases`` is a :class:`~eli_vib.report.common.LazyList`: written by
    :func:`~eli_vib.report.common.json_chunks`, it is made
    :data:`CHUNK_CASES` cases at a time.
    """
    cols = _columns(result)
    n = len(result.values)

    def chunks() -> Iterator[list[dict[str, Any]]]:
        for start in range(0, n, CHUNK_CASES):
            stop = min(start + CHUNK_CASES, n)
            yield [_case(result, cols, i) for i in range(start, stop)]

    tracked = {}
    if result.tracked_hz is not None:
        tracked["modes"] = [_mode_row(m) for m in mode_statistics(result)]
    return {
        "source": source,
        "eli_vib_version": __version__,
        "parameters": [
            {"path": name, "values": np.unique(result.values[:, c])}
            for p, (name, c) in zip(result.params, cols, strict=False)
        ],
        "checks": result.check_names,
        "unstable": int(np.sum(result.unstable)),
        **tracked,
        "cases": LazyList(n, chunks),
        "invalid": [{"case": b.case, "reason": b.reason} for b in result.invalid],
        "not_evaluated": result.not_evaluated,
        "notes": result.notes,
    }


def grid_json(result: StudyResult, source: str) -> Iterator[str]:
    """The JSON of :func:`grid_payload`, in pieces (see ``json_chunks``)."""
    return json_chunks(grid_payload(result, source))


def grid_csv_chunks(result: StudyResult) -> Iterator[str]:
    """:func:`grid_csv` in pieces of :data:`CHUNK_CASES` rows."""
    cols = _columns(result)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    # load factor and stability before the frequencies: the header keeps the
    # form files.guard_output knows (..., f1_hz, ..., f6_hz[, passed, ...])
    header = [p for p, _ in cols] + ["load_factor", "stable"]
    header += [f"f{j + 1}_hz" for j in range(6)]
    if result.passed is not None:
        header += ["passed", "worst_margin"]
    w.writerow(header)
    worst = result.worst_margin
    passed = result.case_passed
    factor = result.load_factor
    n = len(result.values)
    for start in range(0, n, CHUNK_CASES):
        for i in range(start, min(start + CHUNK_CASES, n)):
            row = [f"{result.values[i, c]:.10g}" for _, c in cols]
            stable = _stable(result, i)
            row += (
                ["", ""]
                if stable is None or factor is None
                else [f"{factor[i]:.10g}", str(stable).lower()]
            )
            row += [
                f"{x:.10g}" if result.valid[i] else "" for x in result.frequency_hz[i]
            ]
            if passed is not None and worst is not None:
                row += [
                    str(bool(passed[i])).lower(),
                    "" if np.isnan(worst[i]) else f"{worst[i]:.6g}",
                ]
            w.writerow(row)
        yield buf.getvalue()
        buf.seek(0)
        buf.truncate()
    if n == 0:
        yield buf.getvalue()


def grid_csv(result: StudyResult) -> str:
    """One row per case: values, six frequencies, passed, worst margin."""
    return "".join(grid_csv_chunks(result))


def _margin_text(m: float | None) -> str:
    if m is None:
        return "—"
    if np.isneginf(m):
        return "fails (no margin)"
    return f"{100 * m:+.1f} %"


def _factor_text(result: StudyResult, i: int) -> str:
    """A case's load factor, marked where it tips over (``0.81 unstable``)."""
    stable = _stable(result, i)
    if stable is None or result.load_factor is None:
        return "—"
    lf = float(result.load_factor[i])
    text = "∞" if np.isinf(lf) else f"{lf:.3g}"
    return text if stable else f"{text} unstable"


def grid_table(
    result: StudyResult, source: str, title: str, *, color: bool | None = None
) -> str:
    """One row per case (a summary for large grids)."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    r = result
    cols = _columns(r)

    def draw(console: Console) -> None:
        heading(console, title, source)
        n = len(r.values)
        passed = r.case_passed
        line = f"{n:,} cases"
        if passed is not None:
            which = "evaluated check" if r.not_evaluated else "check"
            line += f", {int(passed.sum()):,} pass every {which}"
        if not r.valid.all():
            line += f", {int((~r.valid).sum()):,} invalid (skipped)"
        unstable = int(np.sum(r.unstable))
        if unstable:
            line += f", {unstable:,} unstable (tip over under their weight)"
        console.print(line)
        t = Table(box=box.SIMPLE_HEAD)
        for p, _ in cols:
            t.add_column(p, justify="right")
        for j in range(6):
            t.add_column(f"f{j + 1} [Hz]", justify="right")
        t.add_column("load factor", justify="right")
        if passed is not None:
            t.add_column("verdict")
            t.add_column("worst margin", justify="right")
        rows, hidden = shown_rows(n, False)
        if n > TABLE_ROWS:
            rows = [*range(TABLE_ROWS // 2), *range(n - TABLE_ROWS // 2, n)]
            hidden = n - TABLE_ROWS
        for i in rows:
            if hidden and i == n - TABLE_ROWS // 2:
                t.add_row(f"... {hidden:,} more", *[""] * (len(cols) + 6))
            row = [fmt(float(r.values[i, c])) for _, c in cols]
            row += [f"{x:.4g}" if r.valid[i] else "—" for x in r.frequency_hz[i]]
            row.append(_factor_text(r, i))
            if passed is not None:
                ok, w_i, _ = _verdict(r, i)
                row += ["pass" if ok else "FAIL", _margin_text(w_i)]
            t.add_row(*row)
        console.print(t)
        if passed is not None and n:
            margins = r.worst_margin
            assert margins is not None
            best = (
                int(np.nanargmax(np.where(r.valid, margins, np.nan)))
                if np.any(r.valid & ~np.isnan(margins))
                else None
            )
            if best is not None:
                values = ", ".join(
                    f"{p} = {fmt(float(r.values[best, c]))}" for p, c in cols
                )
                top = _margin_text(float(margins[best]))
                console.print(f"largest worst-case margin {top} at {values}")
        for b in r.invalid[:5]:
            console.print(f"invalid: case {b.case + 1}: {b.reason}")
        for note in r.notes:
            console.print(f"note: {note}", soft_wrap=True)

    return render(draw, color=color)


def tolerance_payload(
    result: StudyResult,
    summary: ToleranceSummary,
    source: str,
    sampling: str,
    seed: int | None,
    *,
    by_index: bool = False,
) -> dict[str, Any]:
    """The JSON of a tolerance study (contract of issue 11; ``modes``: issue 18).

    ``frequency_hz``: by mode index (ascending in each case); ``modes``: per
    tracked mode of the base design, in its order (empty ``by_index``).
    """
    fq = {"mean": summary.mean, "std": summary.std}
    fq.update({f"p{q:02d}": summary.percentiles[q] for q in PERCENTILES})
    tracked = [] if by_index else [_mode_row(m) for m in summary.modes]
    return {
        "source": source,
        "eli_vib_version": __version__,
        "samples": summary.samples,
        "valid_samples": summary.valid,
        "sampling": sampling,
        "seed": seed,
        "parameters": [p.path for p in result.params],
        "frequency_hz": fq,
        "modes": tracked,
        "tracking": None
        if not tracked
        else {"method": "MAC, mass metric", "ambiguous_below": THRESHOLD},
        "failure_probability": summary.failure_probability,
        "failure_probability_ci95": {k: list(v) for k, v in summary.interval.items()},
        "stability": {
            "unstable": summary.unstable,
            "probability": summary.instability_probability,
            "ci95": list(summary.instability_interval),
        },
        "invalid": [{"case": b.case, "reason": b.reason} for b in result.invalid],
        "not_evaluated": result.not_evaluated,
        "notes": result.notes,
    }


def _mode_row(m: ModeStatistics) -> dict[str, Any]:
    """One tracked mode's statistics (JSON ``modes``)."""
    row: dict[str, Any] = {"mode": m.mode, "label": m.label, "mean": m.mean}
    row["std"] = m.std
    row.update({f"p{q:02d}": m.percentiles[q] for q in PERCENTILES})
    row["ambiguous_fraction"] = m.ambiguous_fraction
    return row


def tolerance_table(
    result: StudyResult,
    summary: ToleranceSummary,
    source: str,
    title: str,
    *,
    color: bool | None = None,
    by_index: bool = False,
) -> str:
    """Per mode statistics and the failure probabilities.

    Per tracked mode (label, ambiguous %) when the modes were tracked, else
    (``by_index``) by mode index.
    """
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    s = summary

    def draw(console: Console) -> None:
        heading(console, title, source)
        console.print(
            f"{s.samples:,} samples of {', '.join(p.path for p in result.params)}"
            + (
                f" ({s.samples - s.valid:,} invalid, skipped)"
                if s.valid < s.samples
                else ""
            )
        )
        if s.modes and not by_index:
            console.print(_tracked_table(s))
        else:
            console.print(_index_table(s))
        lo, hi = s.instability_interval
        console.print(
            f"probability of instability (tipping over under the weight, load "
            f"factor <= 1): {100 * s.instability_probability:.3g} % "
            f"({s.unstable:,} of {s.valid:,} samples; 95 % interval "
            f"{100 * lo:.3g} - {100 * hi:.3g} %)",
            soft_wrap=True,
        )
        if s.failure_probability:
            p = Table(
                box=box.SIMPLE_HEAD,
                title="Probability of failing",
                title_justify="left",
            )
            for c in ("check", "probability", "95 % interval"):
                p.add_column(c, justify="left" if c == "check" else "right")
            items = sorted(
                ((k, v) for k, v in s.failure_probability.items() if k != "any"),
                key=lambda kv: -kv[1],
            )
            shown = [("any", s.failure_probability["any"])] + [
                kv for kv in items if kv[1] > 0
            ]
            for k, v in shown[:30]:
                lo, hi = s.interval[k]
                p.add_row(
                    "any check" if k == "any" else k,
                    f"{100 * v:.3g} %",
                    f"{100 * lo:.3g} - {100 * hi:.3g} %",
                )
            console.print(p)
        for note in result.notes:
            console.print(f"note: {note}", soft_wrap=True)

    return render(draw, color=color)


def _std_text(std: float, mean: float) -> str:
    """A standard deviation; round-off of a mode no sampled input moves reads 0."""
    return f"{std:.3g}" if std > 1e-12 * abs(mean) else "0"


def _index_table(s: ToleranceSummary) -> Any:
    """The statistics by mode index (ascending in each case)."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    t = Table(
        box=box.SIMPLE_HEAD, title="Natural frequencies [Hz]", title_justify="left"
    )
    for c in ("mode", "mean", "std", *(f"p{q}" for q in PERCENTILES)):
        t.add_column(c, justify="right")
    for j in range(6):
        t.add_row(
            str(j + 1),
            f"{s.mean[j]:.4g}",
            _std_text(s.std[j], s.mean[j]),
            *(f"{s.percentiles[q][j]:.4g}" for q in PERCENTILES),
        )
    return t


def _tracked_table(s: ToleranceSummary) -> Any:
    """The statistics per mode of the base design (MAC tracking)."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    t = Table(
        box=box.SIMPLE_HEAD,
        title="Natural frequencies [Hz] per mode of the design as given (MAC "
        f"tracking; ambiguous: MAC below {THRESHOLD:g})",
        title_justify="left",
    )
    heads = ("mode", "label", "mean", "std", *(f"p{q}" for q in PERCENTILES))
    for c in (*heads, "ambiguous"):
        t.add_column(c, justify="left" if c == "label" else "right")
    for m in s.modes:
        t.add_row(
            str(m.mode),
            m.label,
            f"{m.mean:.4g}",
            _std_text(m.std, m.mean),
            *(f"{m.percentiles[q]:.4g}" for q in PERCENTILES),
            f"{100 * m.ambiguous_fraction:.3g} %",
        )
    return t


def tune_payload(
    params: Any,
    before: list[tuple[float, ...]],
    after: list[float],
    bounds: list[tuple[float, float]],
    checks_before: Any,
    checks_after: Any,
    source: str,
    evaluations: int,
    *,
    kept: bool = False,
    improved: bool | None = None,
    found: list[float] | None = None,
    found_checks: Any = None,
    constraints: list[str] | None = None,
    warnings: list[str] | None = None,
    catalog: list[dict[str, Any]] | None = None,
    catalog_found: list[dict[str, Any]] | None = None,
    catalog_file: str | None = None,
) -> dict[str, Any]:
    """The JSON of ``eli-vib tune``: the free values and every check before/after.

    ``catalog`` (``--catalog``): per support group ``{group, supports, type,
    load_n, rating}`` of the result (``type`` null: the input kept), and
    ``catalog_found`` the best choice found (in ``best_found``).

    ``kept``: nothing did better than the input, the result (``after``) is
    the input design; ``improved``: the result's worst margin is above the
    input's (default: not ``kept``); ``found`` and ``found_checks`` the best the search
    found (``best_found``, always given). A ``PATH*`` parameter's values
    are factors, with each support's number in ``values_before`` and
    ``values_after``.
    """
    # a mode's label can change with the values: match checks without it
    after_by_name = {_key(c.name): c for c in checks_after}
    rows = []
    for c in checks_before:
        a = after_by_name.get(_key(c.name))
        rows.append(
            {
                "name": _key(c.name),
                "before": {"passed": c.passed, "value": c.value, "margin": c.margin},
                "after": None
                if a is None
                else {"passed": a.passed, "value": a.value, "margin": a.margin},
            }
        )
    names_before = {_key(c.name) for c in checks_before}
    for c in checks_after:
        if _key(c.name) not in names_before:
            rows.append(
                {
                    "name": _key(c.name),
                    "before": None,
                    "after": {"passed": c.passed, "value": c.value, "margin": c.margin},
                }
            )
    best = checks_after if found_checks is None else found_checks
    out = {
        "source": source,
        "eli_vib_version": __version__,
        "free": [
            _free_row(p, b, a, bd)
            for p, b, a, bd in zip(params, before, after, bounds, strict=True)
        ],
        "constraints": constraints or [],
        "passed": all(c.passed for c in checks_after),
        "result": "input kept" if kept else "tuned",
        # better than the input (not so where the input broke a constraint)
        "improved": (not kept) if improved is None else improved,
        "worst_margin_before": _worst(checks_before),
        "worst_margin_after": _worst(checks_after),
        "best_found": {
            "values": list(after if found is None else found),
            "worst_margin": _worst(best),
            "passed": all(c.passed for c in best),
        },
        "warnings": warnings or [],
        "evaluations": evaluations,
        "checks": rows,
    }
    if catalog is not None:
        out["catalog_file"] = catalog_file
        out["catalog"] = catalog
        out["best_found"]["catalog"] = catalog_found or catalog  # type: ignore[index]
    return out


def _free_row(p: Any, b: tuple[float, ...], a: Any, bd: tuple[float, float]) -> Any:
    """One free parameter's row: before, after, bounds (a factor: and the numbers)."""
    if is_scaled(p):
        return {
            "path": f"{p.path}*",
            "relative": True,
            "before": 1.0,
            "after": a,
            "bounds": list(bd),
            "values_before": list(b),
            # as the rewritten file has them (12 digits of the product)
            "values_after": [float(f"{a * x:.12g}") for x in b],
        }
    return {
        "path": p.path,
        # one value, or each support's where a [*] path differs
        "before": b[0] if len(set(b)) == 1 else list(b),
        "after": a,
        "bounds": list(bd),
    }


def _key(name: str) -> str:
    """A check's name without the mode labels in it (``mode 3 (Z)`` -> ``mode 3``)."""
    return re.sub(r"(mode \d+) \([^()]*\)", r"\1", name)


def _worst(checks: Any) -> float | None:
    margins = [c.margin for c in checks if c.margin is not None]
    return min(margins) if margins else None


def tune_table(
    payload: dict[str, Any], title: str, *, color: bool | None = None
) -> str:
    """The tuned values and every check's margin before and after."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    def draw(console: Console) -> None:
        heading(console, title, payload["source"])
        t = Table(box=box.SIMPLE_HEAD, title="Tuned values", title_justify="left")
        for c in ("parameter", "before", "after", "bounds"):
            t.add_column(c, justify="left" if c == "parameter" else "right")

        def span(v: Any) -> str:
            return (
                fmt(v) if not isinstance(v, list) else f"{fmt(min(v))} … {fmt(max(v))}"
            )

        for f in payload["free"]:
            lo, hi = f["bounds"]
            if f.get("relative"):
                was = f"factor 1 ({span(f['values_before'])})"
                now = f"factor {fmt(f['after'])} ({span(f['values_after'])})"
            else:
                was, now = span(f["before"]), span(f["after"])
            t.add_row(f["path"], was, now, f"{fmt(lo)} … {fmt(hi)}")
        if payload["free"]:
            console.print(t)
        if "catalog" in payload:
            _catalog_table(console, payload)
        for c in payload["constraints"]:
            console.print(f"constraint kept: {c}", soft_wrap=True)
        ct = Table(box=box.SIMPLE_HEAD, title="Checks (margin)", title_justify="left")
        for col in ("check", "before", "after"):
            ct.add_column(col, justify="left" if col == "check" else "right")

        def cell(v: dict[str, Any] | None) -> str:
            if v is None:
                return "—"
            m = v["margin"]
            word = "pass" if v["passed"] else "FAIL"
            return word if m is None else f"{word} {100 * m:+.1f} %"

        for row in payload["checks"]:
            ct.add_row(row["name"], cell(row["before"]), cell(row["after"]))
        console.print(ct)
        wb, wa = payload["worst_margin_before"], payload["worst_margin_after"]
        console.print(
            "worst margin: "
            + ("—" if wb is None else f"{100 * wb:+.2f} %")
            + " before, "
            + ("—" if wa is None else f"{100 * wa:+.2f} %")
            + f" after ({payload['evaluations']:,} designs evaluated)"
        )
        found = payload["best_found"]
        if payload["result"] == "input kept":
            wf = found["worst_margin"]
            console.print(
                "no values inside the bounds do better than the input: the input "
                "design is kept (the best found: "
                + ", ".join(
                    [
                        f"{f['path']} = {fmt(v)}"
                        for f, v in zip(payload["free"], found["values"], strict=True)
                    ]
                    + [f"{g['group']}: {g['type']}" for g in found.get("catalog", [])]
                )
                + ", worst margin "
                + ("—" if wf is None else f"{100 * wf:+.2f} %")
                + ")",
                soft_wrap=True,
            )
        if payload["passed"]:
            console.print(
                "PASS: the input design meets every check"
                if payload["result"] == "input kept"
                else "PASS: the tuned design meets every check"
            )
        else:
            console.print(
                "FAIL: the input design is kept and fails (nothing inside the "
                "bounds does better)"
                if payload["result"] == "input kept"
                else "FAIL: no values inside the bounds meet every check (the best "
                "found is above)"
            )

    return render(draw, color=color)


def _catalog_table(console: Console, payload: dict[str, Any]) -> None:
    """The catalog type chosen per support group, its static loads and rating."""
    from rich import box  # deferred with rich
    from rich.table import Table

    t = Table(
        box=box.SIMPLE_HEAD,
        title=f"Mount types ({payload['catalog_file']})",
        title_justify="left",
    )
    for c in ("group", "supports", "type", "static load [N]", "rating [N]"):
        t.add_column(c, justify="right" if c.endswith("[N]") else "left")
    for g in payload["catalog"]:
        loads = [v for v in g["load_n"] if v is not None]
        load = (
            "—"
            if not loads
            else (
                fmt(loads[0])
                if len(set(loads)) == 1
                else f"{fmt(min(loads))} … {fmt(max(loads))}"
            )
        )
        r = g["rating"]
        rating = "—" if r is None else f"{fmt(r['min'])} … {fmt(r['max'])}"
        kind = "as in the file" if g["type"] is None else g["type"]
        t.add_row(g["group"], ", ".join(g["supports"]), kind, load, rating)
    console.print(t)
