"""Numerical evidence for the report's errata: the thesis' printed equations evaluated as
printed and compared with the derived kernels and independent numerics.

One module per chapter topic (:mod:`.damper`, :mod:`.harmonic`, :mod:`.stochastic`,
:mod:`.nonlinear`, :mod:`.control`); each public function returns a frozen result whose
fields the report section formats and the tests pin. The report sections only present.
"""
