"""Independent references for the tests: evaluations that share no code with
``houbolt_tables`` or ``tablegen`` (neither imports them).

- :mod:`references.kernels`: the strip-averaged and point kernels in Landahl's form,
  double precision (scipy tanh-sinh quadrature);
- :mod:`references.possio`: lift and moment of the oscillating airfoil in 2-D subsonic
  flow, a Galerkin solution of Possio's equation, and Theodorsen's closed form;
- :mod:`references.nonplanar`: influence coefficients between boxes in any planes, from
  the pressure field of an oscillating point force integrated along the streamline
  (mpmath, ``tests/_precompute/nonplanar_mpmath.py``; not Landahl's kernel);
- :mod:`references.compare`: reading the stored reference data and comparing with it.

The stored data are in ``tests/data/``, written by the scripts of ``tests/_precompute/``
(mpmath kernels; ``possio_lift.py`` runs :mod:`references.possio`). Tests import this
package as ``references`` (``pythonpath = ["tests"]`` in pyproject's pytest settings): not
as ``tests.references``, because an installed distribution (panelaero) already puts a
top-level ``tests`` package into site-packages.
"""
