"""``xw.explore()``: the explorer's views as ipywidgets in Jupyter.

The widgets are made from the same :class:`~xyzw.apps.explore.views.View` as the web page's fields, and
each change runs the same :func:`~xyzw.apps.explore.views.update`, shown through the same HTML.
"""

from __future__ import annotations

from typing import Any

from xyzw.apps.explore import views

_CSS = f"<style>{views.STYLE.replace('body {', '.xyzw-explore {')}</style>"


def _require_ipywidgets() -> Any:
    try:
        import ipywidgets  # type: ignore[import-untyped]
    except ImportError:
        raise ImportError("xw.explore() in Jupyter needs ipywidgets: pip install 'xyzw[explore]'") from None
    return ipywidgets


class Explorer:
    """One view as widgets: ``controls`` (by field id), ``output`` (the readouts and drawing as HTML) and
    ``widget`` (what Jupyter shows). :meth:`set` changes a field as a user would."""

    def __init__(self, view: views.View) -> None:
        w = _require_ipywidgets()
        self.view = view
        self._quiet = False
        self.controls: dict[str, Any] = {}
        self.errors: dict[str, Any] = {}
        self.state: dict[str, str] = {f.id: f.default for f in view.fields}
        first = views.update(view, {}, None)
        self.state.update(first.values)
        rows = []
        for f in view.fields:
            if f.kind == "hidden":
                continue
            value = self.state.get(f.id, "")
            if f.kind == "select":
                c = w.Dropdown(options=list(f.options), value=value or f.options[0], description=f.label)
            elif f.range is not None:
                lo, hi, step = f.range
                c = w.FloatSlider(value=float(value or 0), min=lo, max=hi, step=step, description=f.label, continuous_update=True)
            else:
                c = w.Text(value=value, description=f.label)
            c.style = {"description_width": "initial"}
            c.observe(lambda change, fid=f.id: self._changed(fid, change["new"]), names="value")
            self.controls[f.id] = c
            self.errors[f.id] = w.HTML("")
            rows.append(w.VBox([c, self.errors[f.id]]))
        self.output = w.HTML(self._html(first))
        self.widget = w.HBox([w.VBox(rows), self.output], layout=w.Layout(align_items="flex-start"))

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:  # Jupyter shows the widgets
        return self.widget._repr_mimebundle_(**kwargs)

    def _html(self, u: views.Update) -> str:
        return f'{_CSS}<div class="xyzw-explore cols">{views.outputs(self.view, u)}</div>'

    def set(self, field: str, value: Any) -> None:
        """Change ``field`` to ``value`` as a user would (the widget moves and the view updates)."""
        if field not in self.controls:
            raise KeyError(f"`field` must be one of {', '.join(self.controls)}, got {field!r}")
        self.controls[field].value = value

    def _changed(self, field: str, value: Any) -> None:
        if self._quiet:
            return
        self.state[field] = f"{value:g}" if isinstance(value, float) else str(value)
        u = views.update(self.view, self.state, field)
        self._quiet = True
        try:
            for k, v in u.values.items():
                self.state[k] = v
                c = self.controls.get(k)
                if c is not None:
                    c.value = float(v) if isinstance(c.value, float) else v
        finally:
            self._quiet = False
        for k, box in self.errors.items():
            box.value = f'<span class="error" style="color:#b00020">{u.inner.get(f"{k}-error", "")}</span>'
        self.output.value = self._html(u)


def explore(view: str = "orientation") -> Any:
    """Show one of the explorer's views (``"orientation"``, ``"interpolation"``, ``"camera"``, ``"hierarchy"``)
    as widgets in Jupyter; returns the :class:`Explorer`, whose ``widget`` Jupyter displays."""
    if view not in views.VIEWS:
        raise ValueError(f"`view` must be one of {', '.join(map(repr, views.VIEWS))}, got {view!r}")
    return Explorer(views.VIEWS[view])
