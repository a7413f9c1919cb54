"""``symsusp explore``: the interactive design explorer in the browser (the ``explore``
extra: Bokeh)."""

from __future__ import annotations

from symsusp.cli import _vehicle
from symsusp.core.errors import InputError, require_integer


def register(commands, optimize, chart):
    p = commands.add_parser("explore", help="interactive design explorer: a local page "
                            "(127.0.0.1) where sliders move comfort, travel, road holding "
                            "and power at once")
    _vehicle.add_model_option(p, files=True)
    p.add_argument("--rig", metavar="FILE", help="TOML rig file (vehicle and machine); "
                   "default: thesis Table 2.1")
    p.add_argument("--port", default=5006, metavar="N",
                   help="port on 127.0.0.1 (default 5006; 0: a free one)")
    p.add_argument("--no-browser", dest="browser", action="store_false",
                   help="serve only; do not open a browser")
    p.set_defaults(func=run_explore)


def run_explore(args):
    try:
        port = int(str(args.port))
    except ValueError:
        raise InputError(parameter="--port", value=args.port,
                         detail="is not an integer in [0, 65535]") from None
    require_integer("--port", port, 0, 65535)
    try:
        import bokeh  # noqa: F401
    except ImportError:
        raise InputError("symsusp explore needs Bokeh: pip install 'symsusp[explore]'") \
            from None
    from symsusp.explore.design import Explorer
    from symsusp.explore.server import require_port_free, serve
    if port:
        require_port_free(port)
    explorer = Explorer(args.model, args.rig, args.cache)
    explorer.numbers(explorer.default_setting())      # a bad vehicle fails here, not in the page
    return serve(explorer, port, open_browser=args.browser)
