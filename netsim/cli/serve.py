"""Command line of `netsim serve`: the local web playground (issue 16).

`register(sub)` adds the subcommand; `cmd_serve` builds `netsim.serve.app.Server`, prints its
address with the token, opens the browser (unless --no-browser) and serves until Ctrl-C.
Binding anything but a loopback address prints a warning: the token is then the only thing
between the network and the simulator. Heavy modules are imported inside the command.
"""
from __future__ import annotations

import sys

from ..errors import InputError
from .common import CLI


def register(sub) -> None:
    """Add ``serve`` to an argparse subparsers object."""
    s = sub.add_parser("serve", help="a live playground in the browser: edit a netlist, see its"
                       " drawing, plots, analog and transfer function as you type")
    s.add_argument("netlist", nargs="?", help="the netlist to open (default: none; the examples"
                   " of netlists/ are listed)")
    s.add_argument("--port", type=int, default=8765, help="the port (default 8765; 0: any free one)")
    s.add_argument("--host", default="127.0.0.1",
                   help="the address to listen on (default 127.0.0.1: this machine only)")
    s.add_argument("--no-browser", action="store_true", help="do not open a browser")
    s.set_defaults(func=cmd_serve)


def cmd_serve(args) -> int:
    """`netsim serve`: serve until interrupted (exit 0 after Ctrl-C)."""
    import gc
    import os

    gc.enable()   # `main` turns collections off for one short command; a server runs for hours

    from ..serve.app import Server, is_loopback

    if args.netlist is not None:
        from ..read.yamlpos import read_file

        read_file(args.netlist)          # a missing or unreadable file: exit 2 now
    if not 0 <= args.port <= 65535:
        raise InputError(f"--port {args.port}: a port is 0 ... 65535", CLI)
    try:
        srv = Server(args.netlist, host=args.host, port=args.port,
                     examples=os.path.join(os.getcwd(), "netlists"))
    except OSError as exc:
        raise InputError(f"cannot listen on {args.host}:{args.port}: {exc.strerror or exc}", CLI,
                         "another netsim serve may hold the port: try --port 0") from None
    if not is_loopback(args.host.strip("[]")):
        print(f"netsim serve: warning: listening on {args.host}, reachable from other machines;"
              " anyone with the address and token can run simulations here", file=sys.stderr)
    print(f"netsim serve: {srv.url}", flush=True)
    print("netsim serve: Ctrl-C stops it", file=sys.stderr, flush=True)
    import threading

    threading.Thread(target=srv.warm, daemon=True).start()
    if not args.no_browser:
        import webbrowser

        try:
            webbrowser.open(srv.url)
        except Exception:   # noqa: BLE001 - no browser: the printed address is enough
            pass
    try:
        srv.serve_forever()
    except KeyboardInterrupt:
        print("netsim serve: stopped", file=sys.stderr)
    finally:
        srv.server_close()
    return 0
