"""The docs run: every ```python block of the README and of docs/*.md is executed, a page's
blocks in order in one namespace (as a reader would type them), by a fresh interpreter (a snippet
that uses a module it did not import fails), in a folder holding the files they open
(``docs_inputs``). A ```python signature block lists signatures rather than code: the functions
it names must exist and take the keywords it shows."""

from __future__ import annotations

import importlib
import inspect
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import pts
from docs_inputs import blocks, write_files

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
RUNNABLE = [p for p in PAGES if blocks(p, signature=False)]
LISTINGS = [p for p in PAGES if blocks(p, signature=True)]


def _name(page: Path) -> str:
    return str(page.relative_to(ROOT))


def test_the_pages_have_snippets_of_both_kinds() -> None:
    assert len(RUNNABLE) >= 9 and len(LISTINGS) >= 1, (RUNNABLE, LISTINGS)


@pytest.fixture(scope="module")
def inputs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("docs-inputs")
    write_files(folder)
    return folder


@pytest.mark.parametrize("page", RUNNABLE, ids=_name)
def test_every_snippet_of_a_page_runs(page: Path, inputs: Path, tmp_path: Path) -> None:
    work = tmp_path / "work"
    shutil.copytree(inputs, work)
    path = os.pathsep.join([str(Path(pts.__file__).parents[1]), str(Path(__file__).parent)])
    env = {**os.environ, "PYTHONPATH": path}
    p = subprocess.run([sys.executable, str(Path(__file__).with_name("docs_inputs.py")), str(page), str(work)],
                       cwd=work, env=env, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        pytest.fail(p.stderr[-3000:], pytrace=False)


def _resolve(dotted: str, names: dict[str, Any]) -> Any:
    """The object a dotted name of a listing means: ``pts.io.load``, or a name it imported."""
    head, *rest = dotted.split(".")
    if head in names:
        obj = names[head]
    else:
        obj = importlib.import_module(head)
    path = head
    for part in rest:
        path += "." + part
        try:
            obj = getattr(obj, part)
        except AttributeError:
            obj = importlib.import_module(path)
    return obj


def _arguments(text: str, start: int) -> str:
    """The text between the parenthesis at ``start`` and its match."""
    depth = 0
    for k in range(start, len(text)):
        depth += {"(": 1, "[": 1, "{": 1, ")": -1, "]": -1, "}": -1}.get(text[k], 0)
        if depth == 0:
            return text[start + 1:k]
    raise AssertionError(f"no closing parenthesis after {text[start - 20:start + 1]!r}")


def _keywords(arguments: str) -> list[str]:
    """The ``name=`` keywords of one call's argument text (not those of nested calls)."""
    flat, depth = [], 0
    for c in arguments:
        depth += {"(": 1, "[": 1, "{": 1, ")": -1, "]": -1, "}": -1}.get(c, 0)
        flat.append(c if depth == 0 or c in "([{" else " ")
    return re.findall(r"(?<![\w.=!<>])([A-Za-z_]\w*)\s*=(?!=)", "".join(flat))


def _parameters(obj: Any) -> tuple[set[str], bool]:
    """The parameter names of a callable (a class: its constructor), and whether it takes **kwargs."""
    sig = inspect.signature(obj)
    params = sig.parameters.values()
    return {p.name for p in params}, any(p.kind is p.VAR_KEYWORD for p in params)


@pytest.mark.parametrize("page", LISTINGS, ids=_name)
def test_the_signature_listings_name_real_functions_and_keywords(page: Path) -> None:
    checked = 0
    for line, code in blocks(page, signature=True):
        names: dict[str, Any] = {}
        for stmt in re.findall(r"^(from \S+ import .+|import .+)$", code, re.M):
            exec(stmt, names)
        text = "\n".join(ln.split("#", 1)[0] for ln in code.splitlines())  # comments say, not list
        callables = "|".join(["pts", *[re.escape(n) for n in names if not n.startswith("__")]])
        for m in re.finditer(rf"(?<![\w.])((?:{callables})(?:\.\w+)*)\(", text):
            where = f"{_name(page)}:{line}: {m.group(1)}"
            obj = _resolve(m.group(1), names)
            assert callable(obj), f"{where} is not callable"
            params, any_keyword = _parameters(obj)
            rsst_options = set(inspect.signature(pts_rsst_options()).parameters)
            for kw in _keywords(_arguments(text, m.end() - 1)):
                assert kw in params or (any_keyword and kw in rsst_options), \
                    f"{where} takes no keyword {kw!r} (it takes {sorted(params)})"
            checked += 1
    assert checked > 0


def pts_rsst_options() -> Any:
    """The RSST options a ``**options`` parameter takes (pts.rsst, RsstStream)."""
    from pts.scores import rsst_options

    return rsst_options


def test_help_of_rsst_shows_every_option_and_its_default() -> None:
    """``help(pts.rsst)`` and ``inspect.signature`` list the RSST options with their defaults
    (not ``**options``), and the docstring gives each option's default."""
    from pts.scores import rsst_options

    options = inspect.signature(rsst_options).parameters
    shown = inspect.signature(pts.rsst).parameters
    assert list(shown)[:3] == ["x", "n_r", "n_c"]
    assert {k: v.default for k, v in shown.items() if k in options} == {k: v.default for k, v in options.items()}
    doc = inspect.getdoc(pts.rsst) or ""
    entries = re.split(r"\n    (?=[a-z_, ]+: )", doc.split("Args:", 1)[1].split("Returns:", 1)[0])
    described = {name.strip(): text for e in entries if ":" in e
                 for name in e.split(":", 1)[0].split(",") for text in [e.split(":", 1)[1]]}
    missing = [k for k in options if "default" not in described.get(k, "").lower()]
    assert not missing, f"options whose default the docstring does not give: {missing}"
