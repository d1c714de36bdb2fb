"""Closed forms of the kernels: the steady strip-averaged kernel (eqs 43, 45, 68) and the
two-dimensional kernel's closed-form part (eq 67). They need no quadrature, so the
generator and the runtime share them."""
