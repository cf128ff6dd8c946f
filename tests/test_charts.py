"""ui.charts: both ways of drawing a chart (the updating component and st.plotly_chart) carry the
figure they were given, under the key they were given."""
from __future__ import annotations

import json
from pathlib import Path

import plotly.graph_objects as go
import pytest
from streamlit.testing.v1 import AppTest

from test_app_pages import _decode
from ui import charts

#: A page that draws a figure dict and a go.Figure with ui.charts.show.
SCRIPT = """
import plotly.graph_objects as go
from ui import charts
charts.show({"data": [{"type": "scatter", "y": [1.0, 2.0, 4.0], "name": "as a dict"}],
             "layout": {"height": 300}}, key="lean")
charts.show(go.Figure(go.Scatter(y=[3.0, 5.0], name="as a figure")), key="checked",
            config={"scrollZoom": False})
"""


def run(tmp_path, monkeypatch, how: str | None) -> AppTest:
    if how is None:
        monkeypatch.delenv(charts.ENV, raising=False)
    else:
        monkeypatch.setenv(charts.ENV, how)
    page = tmp_path / "page.py"
    page.write_text(SCRIPT)
    at = AppTest.from_file(str(page)).run()
    assert not at.exception, [e.value for e in at.exception]
    return at


def by_key(elements, key):
    found = [e for e in elements if e.proto.id.endswith(f"-{key}")]
    assert len(found) == 1, [e.proto.id for e in elements]
    return found[0].proto


def test_the_component_carries_each_figure_its_config_and_plotly_js(tmp_path, monkeypatch):
    at = run(tmp_path, monkeypatch, None)
    assert not at.get("plotly_chart")
    elements = [e for e in at.get("bidi_component") if e.proto.component_name == "walkfit_plotly_react"]
    assert len(elements) == 2
    lean = json.loads(by_key(elements, "lean").json)
    figure = json.loads(lean["figure"])
    assert figure["data"] == [{"type": "scatter", "y": [1.0, 2.0, 4.0], "name": "as a dict"}]
    assert figure["layout"]["height"] == 300
    assert figure["layout"]["template"] == json.loads(json.dumps(charts._template()))  # the theme's look
    assert lean["config"] == charts.CONFIG
    folder = lean["plotly"].split("/")
    assert folder[0] == "component" and folder[-1] == "plotly.min.js"
    assert (charts.PLOTLY_JS_DIR / "plotly.min.js").stat().st_size > 1_000_000
    checked = json.loads(by_key(elements, "checked").json)
    fig = _decode(json.loads(checked["figure"]))
    assert fig["data"][0]["name"] == "as a figure" and list(fig["data"][0]["y"]) == [3.0, 5.0]
    assert checked["config"] == {**charts.CONFIG, "scrollZoom": False}
    assert Path(charts.REACT_JS).read_text() == by_key(elements, "lean").js_content


def test_plotly_chart_carries_the_same_figures_when_chosen(tmp_path, monkeypatch):
    at = run(tmp_path, monkeypatch, "plotly_chart")
    assert not [e for e in at.get("bidi_component") if e.proto.component_name == "walkfit_plotly_react"]
    elements = at.get("plotly_chart")
    lean = _decode(json.loads(by_key(elements, "lean").spec))
    assert lean["data"][0]["name"] == "as a dict" and list(lean["data"][0]["y"]) == [1.0, 2.0, 4.0]
    checked = _decode(json.loads(by_key(elements, "checked").spec))
    assert checked["data"][0]["name"] == "as a figure"
    assert json.loads(by_key(elements, "checked").config) == {**charts.CONFIG, "scrollZoom": False}


def test_an_unknown_choice_is_refused_by_name(monkeypatch):
    monkeypatch.setenv(charts.ENV, "svg")
    with pytest.raises(ValueError, match=f"{charts.ENV}='svg'.*'react' or 'plotly_chart'"):
        charts.uses_react()


def test_figure_json_keeps_a_figures_own_template():
    fig = go.Figure(layout={"template": "plotly_dark"})
    assert json.loads(charts.figure_json(fig))["layout"]["template"]["layout"]["paper_bgcolor"] == \
        go.Figure(layout={"template": "plotly_dark"}).layout.template.layout.paper_bgcolor
    spec = {"data": [], "layout": {"template": {"layout": {"font": {"size": 20}}}}}
    assert json.loads(charts.figure_json(spec))["layout"]["template"] == {"layout": {"font": {"size": 20}}}
