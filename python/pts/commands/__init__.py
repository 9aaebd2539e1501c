"""The sub-commands of ``pts``, one module each, each exposing ``register(subparsers)``.

The file-based ones (encode, compare, reference, plot, plot-matrix, tune) are thin shells over
library functions (``pts.io``, ``pts.batch``, ``pts.comparison``, ``pts.ranking``, ``pts.plot``,
``pts.tune``); heavy imports happen when a command runs, so ``pts --help`` stays fast.
"""
