"""Roll-and-rise (paper Sec. IV-3): scripted Table II posture switches and ``pts/RollAndRise-v0``."""
