"""The walk (paper Sec. III-A2): the standing scene, the head grid, SS and TS walks and ``pts/Walk-v0``."""
