"""``xyzw explore``: the explorer as a local web app.

Built on Starlette (routing, requests, static files) served by uvicorn, with htmx in the page: each input
posts its form, and the server answers with the changed readouts and drawings as HTML fragments. The page
is server-rendered HTML: plain ``<input>`` and ``<select>`` elements with stable ids, no component
framework between them and ``document.querySelector``, and every number computed here, by xyzw.
"""

from __future__ import annotations

import json
import logging
import threading
import webbrowser
from pathlib import Path
from typing import Any
from urllib.parse import parse_qsl

from xyzw.apps.explore import views

STATIC = Path(__file__).with_name("static")
HOST = "127.0.0.1"  # the explorer is for this machine only
DEFAULT_PORT = 8765
log = logging.getLogger("xyzw.explore")


def require() -> tuple[Any, Any]:
    """Starlette and uvicorn, or an ImportError naming the extra to install."""
    try:
        import starlette
        import uvicorn
    except ImportError:
        raise ImportError("the explorer needs Starlette and uvicorn: pip install 'xyzw[explore]'") from None
    return starlette, uvicorn


def create_app() -> Any:
    """The explorer's ASGI application."""
    require()
    from starlette.applications import Starlette
    from starlette.requests import Request
    from starlette.responses import HTMLResponse, Response
    from starlette.routing import Mount, Route
    from starlette.staticfiles import StaticFiles

    async def index(request: Request) -> Response:
        return HTMLResponse(views.page())

    def endpoint(view: views.View) -> Any:
        async def handle(request: Request) -> Response:
            body = (await request.body()).decode("utf-8", "replace")
            form = dict(parse_qsl(body, keep_blank_values=True))
            trigger = request.headers.get("HX-Trigger")
            try:
                u = views.update(view, form, trigger)
            except Exception as exc:  # the page must keep working: say what went wrong, in one line
                log.warning("%s: %s: %s", view.name, type(exc).__name__, exc)
                return Response(status_code=204, headers={"HX-Trigger": json.dumps({"xyzw-error": {"message": str(exc)}})})
            headers = {"HX-Trigger-After-Swap": json.dumps({"xyzw-update": views.payload(u)})}
            return HTMLResponse(views.fragments(u), headers=headers)

        return handle

    routes: list[Any] = [Route("/", index), *(Route(f"/{v.name}", endpoint(v), methods=["POST"]) for v in views.VIEWS.values())]
    routes.append(Mount("/static", StaticFiles(directory=STATIC), name="static"))
    return Starlette(routes=routes)


def serve(port: int = DEFAULT_PORT, *, open_browser: bool = True, ready: threading.Event | None = None) -> None:
    """Serve the explorer on 127.0.0.1:``port`` until interrupted; open the page unless ``open_browser`` is False."""
    _, uvicorn = require()
    config = uvicorn.Config(create_app(), host=HOST, port=port, log_level="warning", access_log=False)
    server = uvicorn.Server(config)
    url = f"http://{HOST}:{port}/"

    def announce() -> None:
        while not server.started:
            if server.should_exit:
                return
            threading.Event().wait(0.02)
        print(f"xyzw explorer on {url} (Ctrl-C stops it)", flush=True)
        if ready is not None:
            ready.set()
        if open_browser:
            webbrowser.open(url)

    threading.Thread(target=announce, daemon=True).start()
    server.run()
