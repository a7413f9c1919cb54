"""The explorer's page: a Bokeh document over an :class:`~symsusp.explore.design.Explorer`.

Left, the controls (road, weighting, the machine's load resistance, the model's design
parameters with their units and ranges, the chart's limits); in the middle, the design
chart (comfort as colour, harvested power as contours, the travel and road-holding limits
as dashed lines with the designs beyond them greyed, the Pareto set as dots, the chosen
design as a star; a click on the chart moves the design there); right, the chosen
design's frequency responses, its numbers (the command line's own table), and its export
(the vehicle file and the command that reproduces the numbers).

Every change goes through :meth:`_Page._schedule`: the page computes on the next tick
(saying "computing ..." at once where the last update was slow), then says how long it
took; a value the design refuses leaves
the figures as they were and shows its one-line message instead. Its models carry the
names the browser test finds them by: ``status``, ``numbers`` (the
table and the export), ``design-json``, ``command`` and one per control (its
:class:`~symsusp.explore.design.Control` name).
"""

from __future__ import annotations

import html
import json
import sys
import math
import re
import time
import urllib.parse

import numpy as np

from symsusp.core.errors import InputError
from symsusp.explore.design import (CLASSES, CHART_POINTS, VEHICLE_FILE, WEIGHTINGS, Explorer,
                                    shell_command)

RESPONSE_FREQUENCIES = np.geomspace(0.1, 100.0, 300)
"""Frequencies of the response plot, Hz."""

PAGE_TEMPLATE = """{% extends base %}
{% block contents %}
<div>{{ embed(roots.title) }}</div>
<div style="display:grid;grid-template-columns:300px 640px 440px;align-items:start">
  <div>{{ embed(roots.controls) }}</div>
  <div>{{ embed(roots.chart) }}{{ embed(roots.key) }}{{ embed(roots.status) }}</div>
  <div>{{ embed(roots.responses) }}{{ embed(roots.numbers) }}{{ embed(roots.export_panel) }}</div>
</div>
{% endblock %}
"""
"""Where the page's roots go (a Bokeh server template, jinja2)."""

SLOW_UPDATE = 0.05
"""An update longer than this (s) makes the next change say "computing ..." at once."""

_COLUMN_GAP = re.compile(r"\s{2,}")


def table_rows(lines):
    """(quantity, value with unit) of each line of a command's table (label, two or more
    spaces, the rest)."""
    rows = []
    for line in lines:
        parts = _COLUMN_GAP.split(line.strip(), maxsplit=1)
        rows.append((parts[0], parts[1] if len(parts) > 1 else ""))
    return rows


def power_levels(power, count=8):
    """``count`` round contour levels strictly inside the range of ``power`` (W)."""
    finite = power[np.isfinite(power)]
    if finite.size == 0 or finite.max() <= finite.min():
        return []
    low, high = float(finite.min()), float(finite.max())
    step = (high - low) / (count + 1)
    scale = 10.0 ** math.floor(math.log10(step))
    step = max(1.0, round(step / scale)) * scale
    first = math.ceil(low / step + 1e-9) * step
    return [v for v in np.arange(first, high, step)[:count + 2] if low < v < high]


class _Page:
    """The models of one browser session and their callbacks."""

    def __init__(self, doc, explorer: Explorer):
        from bokeh.models import ColumnDataSource
        self.doc = doc
        self.ex = explorer
        self.setting = explorer.default_setting()
        self.busy = False
        self.pending = False
        self.chart_key = None             # what the chart on the page was computed for
        self.last_update = math.inf       # s; the first change says "computing"
        self.sources = {name: ColumnDataSource(data) for name, data in {
            "image": dict(image=[], mask=[], x=[], y=[], dw=[], dh=[]),
            "pareto": dict(k=[], c=[]),
            "design": dict(k=[], c=[]),
        }.items()}

    # -- layout ---------------------------------------------------------------------------
    def build(self):
        from bokeh.layouts import column
        from bokeh.models import ColumnDataSource, Div, TextAreaInput
        controls = self._controls()
        chart = self._chart()
        responses = self._responses()
        # A Div's new text costs the browser a layout of its root (15 ms each for one
        # root holding the whole page, measured), so the page is several roots placed by
        # PAGE_TEMPLATE, and an update changes as few texts as it can: the table, the
        # status, the key and the vehicle file link only when theirs change. (Bokeh's
        # DataTable would cost less but did not redraw its rows on new data in Chromium
        # 156.) Fixed sizes keep each root in its place in the template's grid.
        self.numbers = Div(name="numbers", text="", width=430, height=420,
                           styles={"overflow-y": "auto", "font-size": "12px"})
        self.export = Div(name="export", text="", width=430, height=24)
        self.command_line = TextAreaInput(name="command-line", title="reproduce its numbers:",
                                          value="", rows=3, width=430)
        self.key = Div(name="key", text="", width=600, height=40)
        self.status = Div(name="status", text="", width=600, height=24)
        # the design's JSON and command for programs (the browser test): data, not
        # views, so a change costs the page no layout
        self.json = ColumnDataSource(dict(text=["{}"]), name="design-json")
        self.command = ColumnDataSource(dict(text=["[]"]), name="command")
        model = self.ex.model
        title = Div(text=f"<h2>symsusp explore: {html.escape(model.title)}</h2>"
                         f"<p>vehicle: {html.escape(self.ex.rig_path or 'thesis Table 2.1')}"
                         f" &middot; {CHART_POINTS} &times; {CHART_POINTS} designs, closed "
                         "forms on an ISO 8608 road</p>", width=1300)
        roots = {"title": title, "controls": column(*controls, width=300),
                 "chart": chart, "key": self.key, "status": self.status,
                 "responses": responses, "numbers": self.numbers,
                 "export_panel": column(self.export, self.command_line)}
        self.status.tags = [self.json, self.command]     # in the document, not on the page
        for name, root in roots.items():
            root.name = root.name or name
            self.doc.add_root(root)
        import jinja2
        self.doc.template = jinja2.Template(PAGE_TEMPLATE)
        self.doc.title = f"symsusp explore: {model.name}"
        self._compute()

    def _controls(self):
        from bokeh.models import Select, Slider, Spinner
        widgets = [Select(title="ISO 8608 road class", value=self.setting.road_class,
                          options=list(CLASSES), name="road_class"),
                   Select(title="comfort weighting", value=self.setting.weighting,
                          options=list(WEIGHTINGS), name="weighting")]
        self.widgets = {w.name: w for w in widgets}
        for control in self.ex.controls():
            value = self._value(control.name)
            title = f"{control.label}, {control.unit}" if control.unit not in ("", "1") \
                else control.label
            if control.name in ("speed_kmh", "footprint", "spring_constant", "travel_limit",
                                "tyre_load_limit"):
                widget = Slider(title=title, start=control.low, end=control.high,
                                step=control.step, value=value, name=control.name,
                                format="0[.]000", width=280)
            else:
                widget = Spinner(title=title, low=control.low, high=control.high,
                                 step=control.step, value=value, name=control.name,
                                 width=280)
            self.widgets[control.name] = widget
            widgets.append(widget)
        for name, widget in self.widgets.items():
            widget.on_change("value", self._on_change(name))
        return widgets

    def _value(self, name):
        s = self.setting
        return s.values[name] if name in s.values else getattr(s, name)

    def _chart(self):
        from bokeh.models import ColorBar, LinearColorMapper
        from bokeh.palettes import Viridis256
        from bokeh.plotting import figure
        from bokeh.events import Tap
        k_lo, k_hi = self.ex.spring_range()
        c_max = self.ex.rig.maximum_damping
        p = figure(width=620, height=520, x_range=(k_lo, k_hi), y_range=(0.0, c_max),
                   tools="tap,pan,wheel_zoom,box_zoom,reset,save", name="chart",
                   x_axis_label="spring constant k, N/m",
                   y_axis_label="electrical damping c, N·s/m",
                   title="design chart: comfort (colour), harvested power E_P (white, W)")
        self.mapper = LinearColorMapper(palette=Viridis256)
        p.image(image="image", x="x", y="y", dw="dw", dh="dh", color_mapper=self.mapper,
                source=self.sources["image"])
        shade = LinearColorMapper(palette=["#00000000", "#ffffffb0"], low=0, high=1)
        p.image(image="mask", x="x", y="y", dw="dw", dh="dh", color_mapper=shade,
                source=self.sources["image"])
        self.bar = ColorBar(color_mapper=self.mapper, title="", width=12)
        p.add_layout(self.bar, "right")
        self.power_lines = None
        self.limit_lines = {}
        self.markers = [
            p.scatter("k", "c", source=self.sources["pareto"], size=3, color="black",
                      legend_label="Pareto set (comfort vs power)"),
            p.scatter("k", "c", source=self.sources["design"], marker="star", size=20,
                      color="red", line_color="white", legend_label="chosen design")]
        p.legend.location = "top_left"
        p.legend.background_fill_alpha = 0.6
        p.on_event(Tap, self._on_tap)
        self.figure = p
        return p

    def _responses(self):
        from bokeh.models import ColumnDataSource
        from bokeh.palettes import Category10_10
        from bokeh.plotting import figure
        names = self.ex.model.declared_responses
        self.sources["responses"] = ColumnDataSource(
            {"f": RESPONSE_FREQUENCIES, **{n: np.ones_like(RESPONSE_FREQUENCIES)
                                           for n in names}})
        p = figure(width=430, height=300, x_axis_type="log", y_axis_type="log",
                   title="frequency responses of the chosen design, per metre of road",
                   x_axis_label="frequency, Hz", tools="pan,wheel_zoom,reset,save")
        for i, name in enumerate(names):
            unit = self.ex.model.responses[name]["unit"]
            p.line("f", name, source=self.sources["responses"], color=Category10_10[i % 10],
                   legend_label=f"{name} ({unit} per m)", line_width=2)
        p.legend.label_text_font_size = "8pt"
        p.legend.location = "bottom_left"
        p.legend.background_fill_alpha = 0.6
        return p

    # -- callbacks ------------------------------------------------------------------------
    def _on_change(self, name):
        def callback(attr, old, new):
            if self.busy:
                return
            try:
                self.setting = self.setting.changed(name, new)
            except InputError as exc:
                self._error(exc)
                return
            self._schedule()
        return callback

    def _on_tap(self, event):
        if event.x is None or event.y is None:
            return
        rig = self.ex.rig_for(self.setting)
        k_lo, k_hi = self.ex.spring_range()
        k = min(max(float(event.x), k_lo), k_hi)
        c = min(max(float(event.y), rig.maximum_damping / CHART_POINTS), rig.maximum_damping)
        low, high = self.ex.load_range()
        r_load = min(max(float(rig.load_resistance(c)), low), high)
        self.setting = self.setting.changed("spring_constant", k).changed("load_resistance",
                                                                          r_load)
        self.busy = True                  # the widgets follow; one update, not two
        try:
            self.widgets["spring_constant"].value = k
            self.widgets["load_resistance"].value = r_load
        finally:
            self.busy = False
        self._schedule()

    def _schedule(self):
        """Compute on the next tick; changes that arrive meanwhile are computed once,
        after. Where the last update took longer than :data:`SLOW_UPDATE`, say
        "computing ..." first (the message reaches the page before the work starts; a
        message of its own costs the browser a layout, so a quick update goes without)."""
        if self.pending:
            return
        self.pending = True
        if self.last_update > SLOW_UPDATE:
            self._say("computing ...", "#555555")
        self.doc.add_next_tick_callback(self._compute)

    def _error(self, exc):
        self._say(f"refused: {exc}", "#b00020")

    def _say(self, text, color):
        self.status.text = f"<span style='color:{color}'>{html.escape(text)}</span>"

    def _compute(self):
        self.pending = False
        start = time.perf_counter()
        try:
            self.ex.check(self.setting)
            key = self.ex.chart_key(self.setting)
            # moving the design (k, R_load) moves only the star: the chart stays
            chart = None if key == self.chart_key else self.ex.chart(self.setting)
            numbers, lines = self.ex.numbers(self.setting)
            responses = self.ex.responses(self.setting, RESPONSE_FREQUENCIES)
        except InputError as exc:
            self._error(exc)
            return
        except Exception as exc:         # a bug: one line on the terminal, the page says so
            print(f"symsusp explore: internal error: {type(exc).__name__}: {exc}",
                  file=sys.stderr)
            self._error(f"internal error ({type(exc).__name__}), reported on the terminal")
            return
        self._show(chart, numbers, lines, responses)
        if chart is not None:
            self.chart_key = key
        self.last_update = time.perf_counter() - start
        elapsed = 1e3 * self.last_update
        self._say(f"updated in {elapsed:.0f} ms", "#1b5e20")

    # -- showing results ------------------------------------------------------------------
    def _show(self, chart, numbers, lines, responses):
        """Put the results on the page; ``chart`` None: the chart on the page stands."""
        if chart is not None:
            self._show_chart(chart)
        self.sources["design"].data = dict(k=[self.setting.values["spring_constant"]],
                                           c=[self.ex.damping(self.setting)])
        self._show_numbers(numbers, lines, responses)

    def _show_chart(self, chart):
        k, c = chart.spring_constants, chart.dampings
        dk, dc = k[1] - k[0], c[1] - c[0]
        x, y, dw, dh = k[0] - dk / 2, c[0] - dc / 2, k[-1] - k[0] + dk, c[-1] - c[0] + dc
        # float32 halves what goes to the browser (colours need no more digits)
        self.sources["image"].data = dict(image=[chart.comfort.astype(np.float32)],
                                          mask=[(~chart.feasible).astype(np.uint8)],
                                          x=[x], y=[y], dw=[dw], dh=[dh])
        finite = chart.comfort[np.isfinite(chart.comfort)]
        self.mapper.low, self.mapper.high = float(finite.min()), float(finite.max())
        self.bar.title = f"{chart.comfort_label}, m/s²"
        self._contours(chart)
        self.sources["pareto"].data = dict(k=chart.pareto_k, c=chart.pareto_c)

    def _show_numbers(self, numbers, lines, responses):
        cells = "".join(f"<tr><td>{html.escape(q)}</td><td style='text-align:right'>"
                        f"{html.escape(v)}</td></tr>" for q, v in table_rows(lines))
        self.numbers.text = ("<table style='border-collapse:collapse;width:100%'><tr><th "
                             "style='text-align:left'>quantity (symsusp stochastic)</th><th "
                             f"style='text-align:right'>value</th></tr>{cells}</table>")
        self.json.data = dict(text=[json.dumps(numbers)])
        self.sources["responses"].data = {"f": RESPONSE_FREQUENCIES, **responses}
        argv = self.ex.command(self.setting)
        self.command.data = dict(text=[json.dumps(argv)])
        self.command_line.value = shell_command(argv)
        link = ""
        if self.ex.vehicle_changed(self.setting) or not self.ex.is_file:
            data = urllib.parse.quote(self.ex.vehicle_file(self.setting))
            link = (f"<a download='{VEHICLE_FILE}' href='data:text/plain;charset=utf-8,{data}'>"
                    f"download the vehicle file ({VEHICLE_FILE})</a>, which the command "
                    "reads")
        text = f"<b>the chosen design</b>: {link}" if link else "<b>the chosen design</b>"
        if text != self.export.text:             # only then: a layout of the page
            self.export.text = text

    def _contours(self, chart):
        from bokeh.plotting.contour import contour_data
        k, c = chart.spring_constants, chart.dampings
        levels = power_levels(chart.power)
        key = ["white lines: E_P = " + ", ".join(f"{v:g}" for v in levels) + " W"
               if levels else "E_P varies too little for contour lines",
               f"dashed red: RMS travel = {self.setting.travel_limit:g} m"]
        if chart.tyre_load is not None:
            key.append(f"dashed orange: RMS dynamic tyre load = "
                       f"{self.setting.tyre_load_limit:.3g} of static")
        key.append("greyed: beyond a limit; click the chart to move the design")
        text = "<small>" + "; ".join(html.escape(k) for k in key) + "</small>"
        if text != self.key.text:                # only then: a layout of the page
            self.key.text = text
        if len(levels) >= 1:
            data = contour_data(k, c, chart.power, levels, want_fill=False)
            if self.power_lines is None:
                self.power_lines = self.figure.contour(k, c, chart.power, levels,
                                                       line_color="white",
                                                       line_width=1)
            else:
                self.power_lines.set_data(data)
        limits = [("travel", chart.travel, self.setting.travel_limit, "#ff5252")]
        if chart.tyre_load is not None:
            limits.append(("tyre load", chart.tyre_load, self.setting.tyre_load_limit,
                           "#ffab40"))
        for name, values, limit, color in limits:
            # a limit the whole chart is inside (or beyond) has no line: a level above
            # every value draws none
            inside = np.nanmin(values) < limit < np.nanmax(values)
            level = [limit] if inside else [float(np.nanmax(values)) * 2]
            if name not in self.limit_lines:
                self.limit_lines[name] = self.figure.contour(
                    k, c, values, level, line_color=color,
                    line_dash="dashed", line_width=2)
            else:
                self.limit_lines[name].set_data(contour_data(k, c, values, level,
                                                             want_fill=False))
        # the markers stay on top of the lines added on the first update
        top = [r for r in self.figure.renderers if r in self.markers]
        self.figure.renderers = [r for r in self.figure.renderers if r not in top] + top


def build_document(doc, explorer: Explorer) -> None:
    """Fill a Bokeh document with the explorer's page (one per browser session)."""
    _Page(doc, explorer).build()


__all__ = ["RESPONSE_FREQUENCIES", "build_document", "power_levels", "table_rows"]
