"""The playground floor: `netsim serve`'s local web app (issue 16).

It sits between report and cli: it calls the floors below (load, check, run, dual, compare,
tf, draw) in process for a browser, and never parses argv or prints (`netsim.cli.serve` does).
Its static assets (the editor and plot bundle, built from `web/`) ship in `static/`.
"""
