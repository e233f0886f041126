"""Builds dmgait's C extension; everything else about the package is in setup.cfg."""

import setuptools

setuptools.setup(ext_modules=[
    setuptools.Extension(
        'dmgait._control_step', ['dmgait/_control_step.c'],
        # No fused multiply-adds: the C does the arithmetic of its Python docs
        # in the same order, to the same bits.
        extra_compile_args=['-ffp-contract=off']),
])
