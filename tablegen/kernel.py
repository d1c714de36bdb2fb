"""The direct strip-averaged kernel under the name the public contract gives it
(``tablegen.kernel.kbar`` and friends); it lives in :mod:`tablegen.strip.kernel`."""

from tablegen.strip.kernel import kbar, kbar_row, kbar_steady, kernel, wake_constant

__all__ = ["kbar", "kbar_row", "kbar_steady", "kernel", "wake_constant"]
