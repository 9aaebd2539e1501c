"""The sit-up (paper Sec. III-A1): the SS task, the TS teacher, the fine sit-up and ``pts/SitUp-v0``."""
