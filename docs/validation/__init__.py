"""The validation report: regenerate ``docs/validation.md`` and its six figures from the code.

What it computes
----------------
1. ``fig1_kernel.png``: the strip-averaged kernel F_n(X) by direct quadrature
   (``tablegen.kernel``) and by table lookup (``houbolt_tables.load_table().kbar``) for
   n = 0, 1, 3 at two (kappa, M), -8 <= X <= 8 strip widths.
2. ``fig2_table_error.png``: the shipped 3-D table's interpolation error over its
   domain, the worst |F_table - F| / (|F| + 0.01) over random (n, M) in each
   (log|X|, kappa) cell, both signs of X and the bridge |X| < 0.05 (n >= 1), with a
   dense scan of the near strips along the edges of the (kappa, M) domain.
3. ``fig3_airfoil.png``: the 2-D airfoil, convergence in the box count to Theodorsen
   (M = 0) and loads against an independent Galerkin solution of Possio's equation
   (``tests/data/possio_lift.csv``) at M = 0.5 and 0.7.
4. ``fig4_steady_cla.png``: steady lift slope of rectangular wings against aspect
   ratio, Richardson-extrapolated over spanwise refinement, with panelaero's vortex
   lattice on the same grids and the slender-wing and lifting-line limits.
5. ``fig5_oscillatory.png``: lift and moment of a pitching AR = 2 wing at M = 0.5,
   0 <= k <= 1, against panelaero's doublet lattice on the same boxes.
6. ``fig6_assembly_time.png``: matrix assembly time against box count, this package
   and panelaero, measured in the same run.

Besides the figures it measures the table at small kappa (against the kernel's
frequency-dependent part), the lookup speed (1e6 random points), the doublet lattice's
same-strip difference and the numbers behind the report's errata, and writes
``validation.md`` from the template ``report.md.in``: every number in the report is
filled in from this run.

The modules
-----------
- :mod:`.cases`: one function per case, returning numbers (dicts of floats and arrays);
- :mod:`.plots`: one function per figure, drawing a case's numbers (the only module
  that imports matplotlib);
- :mod:`.report` and ``report.md.in``: the report's text, filled with the numbers;
- :mod:`.run`: :func:`.run.main`, which runs the cases, plots and writes the report
  (nothing is imported with the package itself: :mod:`.wings` and :mod:`.cases` come
  without matplotlib);
- :mod:`.wings` (the wings of the assembly timing, as ``bench/run.py``) and
  the independent references of ``tests/references/`` (Theodorsen, Possio, Section VII's
  printed tables), on the path as the Makefile and pytest put them.

How long it takes
-----------------
One to two minutes on the project's 2-core machine: measured 63 s with the machine
otherwise idle and 2 minutes while it was shared with other work (the report states the
time of the run that wrote it). Most of it is figure 6: panelaero's doublet lattice at
1,600 boxes (15 to 25 s for each of the two wings) and our swept 6,400-box assembly
(10 to 14 s). With ``--quick`` every case runs on reduced sizes (the smoke test
``tests/test_validate.py`` does this), in about ten seconds.

How to run it
-------------
From the top of a checkout (``make validate`` does this with the project's venv)::

    python docs/validate.py                      # writes docs/validation.md, docs/fig*.png
    python docs/validate.py --out /tmp/v         # somewhere else
    python docs/validate.py --out /tmp/v --quick # reduced sizes

Needs matplotlib and panelaero (the ``plot`` and ``dev`` extras).
"""
