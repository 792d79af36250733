"""Floor 6, studies: measured data, fitting, parameter sweeps, ride comfort, and the
value parsers their options share.

measure (the measured CSV and its comparison with a simulation), align (the time shift and
the processing that put both records on one grid), fit (least squares), sweep (the plan and
its run) with sweep_file (the results file, resume) and sweep_pool (local pool, Dask),
comfort (Sperling's Wz, ISO 2631-1 a_w), options (the option values' parsers). Nothing here
prints: the command line (netsim.cli.study) does.
"""
