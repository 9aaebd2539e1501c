"""The tasks built on the physics base of :mod:`pts.sim`: the sit-up, the walk and roll-and-rise."""
