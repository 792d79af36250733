"""The `netsim` command line: a thin layer over the API, with the contract's exit statuses.

Heavy modules (numpy, scipy, pint, matplotlib) are imported inside the commands, so
`netsim --help` answers at once.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

from .common import EXIT_INPUT, EXIT_MISMATCH, EXIT_OK, EXIT_SIM, add_json, add_out, add_set, overrides, positive_float
from .progress import simulation_progress

# command modules: each has register(subparsers) and keeps heavy imports inside its commands
PLUGINS = ("netsim.cli.freq", "netsim.cli.author", "netsim.cli.study", "netsim.cli.interop",
           "netsim.cli.importer", "netsim.cli.serve", "netsim.cli.fmu")


class _Parser(argparse.ArgumentParser):
    """argparse, with command-line mistakes in netsim's error format (exit 2)."""

    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(EXIT_INPUT, f"netsim: error: {message}\n")


def _resolve(name: str) -> str:
    from ..analogies.compare import resolve_name

    return resolve_name(name)


def check_plot(path: str) -> None:
    """An explicit --plot file: a suffix netsim can write, in a place it can write (else an
    input error at once, before anything is simulated)."""
    from ..model.results import check_writable
    from ..report.plotting import image_format

    image_format(path)
    check_writable(path, what="the plot")


def check_outputs(net, out_dir: str, plot: str | None) -> None:
    """Before a run: the results folder, an explicit --plot PNG and the file names derived
    from the netlist's name can all be written (else an input error, and nothing is run)."""
    from ..model.results import check_name, check_writable

    check_writable(out_dir, folder=True, what="results")
    check_name(net, out_dir)
    if plot:
        check_plot(plot)


def cmd_run(args) -> int:
    """Run every analysis of a netlist; print the summary (or JSON); write CSV and PNG."""
    from ..engine.transient import simulate_transient
    from ..model.netlist import load
    from ..errors import InputError

    net = load(args.netlist, overrides=overrides(args.set), probes=args.probe or None)
    if not net.analyses:
        raise InputError("the netlist has no analyses to run", net.where(),
                         "add analyses: {transient: {stop: 1 s, step: 1 ms}}")
    out_dir = args.out
    check_outputs(net, out_dir, args.plot or None)   # before simulating: fail at once, write nothing
    for note in getattr(net, "warnings", ()):       # found while reading values (check says them too)
        print(note.line(), file=sys.stderr)
    report = {"netlist": net.name, "analyses": {}}
    for kind, an in net.analyses.items():
        if kind == "operating_point":       # B3: the static equilibrium
            from ..analysis.operating_point import operating_point

            op = operating_point(net)
            report["analyses"][kind] = op.as_dict()
            if not args.json:
                print(f"{net.title}: operating point (sources at t = 0, every derivative zero)")
                print(op.table())
            continue
        if kind != "transient":   # ac, transfer_function, modes
            from .freq import run_analysis

            entry, text = run_analysis(net, kind, an, out_dir, args.plot, args.json, at=args.at)
            report["analyses"][kind] = entry
            if not args.json:
                print(text)
            continue
        prog = simulation_progress(an.stop, sys.stderr.isatty())
        try:
            res = simulate_transient(net, an, None, prog)
        finally:
            prog.clear()
        csv_path = res.to_csv(os.path.join(out_dir, f"{net.name}.csv"))
        entry = {"points": int(len(res.t)), "t_stop": float(an.stop), "probes": res.stats(),
                 "csv": csv_path, "method": res.method, "seconds": round(float(res.seconds), 4)}
        if res.initial_modes:               # switched elements (B2): their modes and events
            entry["initial_modes"] = res.initial_modes
            entry["events"] = res.events
        report["analyses"]["transient"] = entry
        if args.plot is not None:
            from ..report.plotting import plot_transient

            png = args.plot or os.path.join(out_dir, f"{net.name}.png")
            plot_transient(res, png)
            entry_png = png
        else:
            entry_png = None
        if not args.json:
            print(f"{net.title}: transient 0 .. {an.stop:g} s, {len(res.t)} points"
                  f" ({res.method}, {res.seconds:.2f} s)")
            print(res.table())
            if res.initial_modes:
                counts = ", ".join(f"{name} {n}" for name, n in res.event_counts().items())
                print(f"  events (mode changes after t = 0): {counts}")
            print(f"wrote {csv_path}" + (f" and {entry_png}" if entry_png else ""))
    if args.json:
        print(json.dumps(report, indent=2))
    return EXIT_OK


def cmd_compare(args) -> int:
    """Simulate two netlists side by side; exit 0 when every pair is within --tol, else 1."""
    from ..model.netlist import load
    from ..analogies.compare import compare
    from ..report.compare_plot import plot_comparison

    if args.b.lower().endswith(".csv"):   # a netlist against measured data
        from .study import compare_measured

        args.a = _resolve(args.a)
        return compare_measured(args)
    net_a = load(_resolve(args.a))
    net_b = load(_resolve(args.b))
    if args.plot:
        check_plot(args.plot)
    elif args.plot is not None:
        from ..model.results import check_writable

        check_writable(args.out, folder=True, what="results")
        check_writable(os.path.join(args.out, f"{net_a.name}_vs_{net_b.name}.png"), what="the plot")
    cmp = compare(net_a, net_b, tol=args.tol)
    for p in cmp.unpaired:
        print(f"netsim: warning: probe {p} of {net_a.name} has no partner in {net_b.name}",
              file=sys.stderr)
    for w in cmp.unit_warnings:
        from ..errors import escape

        print(f"netsim: warning: {escape(w)}", file=sys.stderr)
    png = None
    if args.plot is not None:
        png = args.plot or os.path.join(args.out, f"{net_a.name}_vs_{net_b.name}.png")
        plot_comparison(cmp, png, f"{net_a.title}\nvs {net_b.title}")
    if args.json:
        print(json.dumps(cmp.as_dict(), indent=2))
    else:
        print(f"{net_a.name} (A) vs {net_b.name} (B), {len(cmp.t)} points, tolerance {args.tol:g}")
        print(cmp.table())
        verdict = "every pair within tolerance" if cmp.ok else "some pairs out of tolerance"
        print(verdict + (f"; wrote {png}" if png else ""))
    return EXIT_OK if cmp.ok else EXIT_MISMATCH


def cmd_dual(args) -> int:
    """Write the analog netlist of the other domain (stdout, or -o FILE)."""
    from ..model.netlist import load, loads
    from ..analogies.dual import build, dual_name, write
    from ..analogies.options import parse_domains, parse_scales
    from ..model.results import atomic_write, check_name, check_writable

    scale = parse_scales(args.scale)
    net = load(args.netlist, overrides=overrides(args.set))
    check_name(net, os.path.dirname(args.output or "") or ".",
               len(dual_name(net.name, args.analogy, scale)) - len(net.name))
    if args.output:
        check_writable(args.output, what="the netlist")
    d = build(net, args.analogy, scale, domains=parse_domains(args.domains), to=args.to)
    text = write(d, args.output)
    loads(text, file=args.output or "<dual>")   # what we write must load
    for p in d.unpaired:
        print(f"netsim: warning: probe {p} has no single {args.analogy} counterpart; left out",
              file=sys.stderr)
    if args.output:
        atomic_write(args.output, lambda fh: fh.write(text), what="the netlist")
        S = d.scale
        at = (f"scale {S:g}" if not isinstance(S, dict)
              else "scales " + ", ".join(f"{k} {v:g}" for k, v in S.items()))
        print(f"wrote {args.output}: {len(d.elements)} elements, {d.analogy} analog of {net.name}"
              f" at {at}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="netsim", description="Simulate mechanical and electrical networks written as"
                " YAML netlists (modified nodal analysis), and their analogs.")
    import netsim   # its version: a constant of the root package (not its API)

    p.add_argument("--version", action="version", version=f"netsim {netsim.__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    r = sub.add_parser("run", help="run a netlist's analyses; print a summary; write CSV (and PNG)")
    r.add_argument("netlist", help="the netlist file (YAML)")
    add_out(r)
    r.add_argument("--plot", nargs="?", const="", default=None, metavar="PNG",
                   help="write a PNG of the probes (default DIR/NAME.png)")
    add_json(r)
    add_set(r)
    r.add_argument("--at", choices=("operating_point", "rest"), default=None,
                   help="linearise a network with laws or switched elements for its ac,"
                        " transfer_function and modes analyses at its operating point (default)"
                        " or at rest")
    r.add_argument("--probe", action="append", metavar="P", help="record this probe (repeatable);"
                   " replaces the netlist's probes")
    r.set_defaults(func=cmd_run)

    c = sub.add_parser("compare", help="simulate two netlists side by side and report their correspondence")
    c.add_argument("a", metavar="A", help="netlist path or name (NAME.yaml or *_NAME.yaml, in netlists/ or here)")
    c.add_argument("b", metavar="B", help="netlist path or name")
    c.add_argument("--tol", type=positive_float, default=1e-6, help="relative tolerance (default 1e-6)")
    c.add_argument("--plot", nargs="?", const="", default=None, metavar="PNG",
                   help="write the overlay plot (default DIR/A_vs_B.png)")
    add_json(c)
    add_out(c)
    from .study import add_measured_arguments

    add_measured_arguments(c)   # B may be a measured CSV (Tables IV/V of the paper)
    c.set_defaults(func=cmd_compare)

    d = sub.add_parser("dual", help="write the analogous netlist of the other domain")
    d.add_argument("netlist", help="the netlist file (YAML)")
    d.add_argument("--analogy", choices=("mobility", "impedance"), default="mobility",
                   help="mobility (force-current, same topology; default) or impedance"
                   " (force-voltage, planar dual)")
    d.add_argument("--scale", action="append", metavar="S|DOMAIN=S",
                   help="impedance scale S of the analogy (default 1; the paper uses 100);"
                   " DOMAIN=S gives one converted domain its own (repeatable)")
    d.add_argument("--domains", metavar="D1,D2",
                   help="convert only these domains into electrical (default: every other one)")
    d.add_argument("--to", metavar="DOMAIN",
                   help="convert an electrical network back into this domain (translational)")
    d.add_argument("-o", "--output", metavar="OUT.yaml", help="write here (default: stdout)")
    d.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="override a parameter (the generated netlist carries the value)")
    d.set_defaults(func=cmd_dual)
    import importlib

    for mod in PLUGINS:
        importlib.import_module(mod).register(sub)
    return p


def main(argv=None) -> int:
    """Entry point of the console script.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: sys.argv[1:]).

    Returns
    -------
    int
        The exit status of the contract: 0 ok, 1 a comparison out of tolerance, 2 an input
        error, 3 a simulation error (or an internal one), 130 interrupted.
    """
    import gc

    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")   # BLAS threads made the small dense path 4x slower
    from .lazy import defer

    defer()   # numpy.testing and numpy.f2py, which scipy's import touches, load only if used
    was = gc.isenabled()
    gc.disable()   # a short run that builds large acyclic structures: collections only cost
    try:
        return _main(argv)
    finally:
        if was:
            gc.enable()


def _main(argv) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_INPUT
    from ..errors import NetsimError

    try:
        return args.func(args)
    except NetsimError as exc:
        for line in exc.lines():
            print(line, file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("netsim: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as exc:  # never a traceback for the user; NETSIM_DEBUG=1 shows it
        from ..errors import missing_dependency

        missing = missing_dependency(exc) if isinstance(exc, ImportError) else None
        if missing is not None:   # an optional dependency not installed: say which extra
            for line in missing.lines():
                print(line, file=sys.stderr)
            return missing.exit_code
        if os.environ.get("NETSIM_DEBUG"):
            raise
        print(f"netsim: internal error: {type(exc).__name__}: {exc}"
              " (please report it; NETSIM_DEBUG=1 shows the traceback)", file=sys.stderr)
        return EXIT_SIM


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
