"""The tasks' discrete actions: the default names a0, a1, a2 (= keep) and the action check."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: The default action names, by action index: the paper's sit-up a0, a1, a2 (= keep).
DEFAULT_ACTIONS: tuple[str, ...] = ("a0", "a1", "a2")
#: The "keep" action's index (in the paper's and the fine sit-up's action sets).
KEEP = 2


def check_action(action: object, actions: Sequence[str] = DEFAULT_ACTIONS) -> int:
    """``action`` as an int index into ``actions`` (default the paper's a0, a1, a2 = keep);
    TypeError / ValueError otherwise."""
    allowed = "{" + ", ".join(str(i) for i in range(len(actions))) + "}"
    names = ", ".join(f"{a}=keep" if i == KEEP else a for i, a in enumerate(actions))
    if isinstance(action, (bool, np.bool_)) or not isinstance(action, (int, np.integer)):
        if isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer):
            action = int(action)
        else:
            raise TypeError(f"action must be an int in {allowed} ({names}), got {type(action).__name__} {action!r}")
    if not 0 <= int(action) < len(actions):
        raise ValueError(f"action must be in {allowed} ({names}), got {action}")
    return int(action)
