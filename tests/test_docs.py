"""The documentation site (make docs): API coverage, offline MathML math, gallery ran.

These read the site that ``make docs`` built into docs/_build/html (CI builds it right
before the tests); without a build, or with one older than the sources, they are skipped.
"""

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest

import symsusp

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "docs" / "_build" / "html"

def _build_state() -> str:
    """"" when docs/_build/html is a build of the current sources, else why not."""
    inventory = HTML / "objects.inv"
    if not inventory.exists():
        return "docs not built: run `make docs`"
    built = inventory.stat().st_mtime
    sources = [*(ROOT / "src" / "symsusp").rglob("*.py"), *(ROOT / "generated").glob("*.py"),
               *(ROOT / "examples" / "gallery").glob("*.py"), *(ROOT / "docs").glob("*.rst")]
    if any(p.stat().st_mtime > built for p in sources if p.name != "notes.rst"):
        return "docs build is older than the sources: run `make docs` (CI builds it first)"
    return ""


pytestmark = pytest.mark.skipif(bool(_build_state()), reason=_build_state() or "built")


def public_modules():
    names = ["symsusp"]
    for info in pkgutil.walk_packages(symsusp.__path__, "symsusp."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return sorted(names)


def public_objects(module):
    """Functions and classes a module offers: its ``__all__``, else what it defines."""
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, obj in vars(module).items()
                 if not n.startswith("_") and getattr(obj, "__module__", None) == module.__name__
                 and (inspect.isfunction(obj) or inspect.isclass(obj))]
    return [n for n in names
            if inspect.isfunction(getattr(module, n)) or inspect.isclass(getattr(module, n))]


@pytest.fixture(scope="module")
def inventory():
    from sphinx.util.inventory import InventoryFile
    with open(HTML / "objects.inv", "rb") as f:
        inv = InventoryFile.load(f, str(HTML), lambda base, uri: uri)
    if hasattr(inv, "data"):  # Sphinx >= 8.2
        return {(domain, name) for domain, entries in inv.data.items() for name in entries}
    return {(domain, name) for domain, entries in inv.items() for name in entries}


def test_every_public_module_and_function_is_in_the_api_reference(inventory):
    documented = {name for _, name in inventory}
    missing = []
    for name in public_modules():
        module = importlib.import_module(name)
        if ("py:module", name) not in inventory:
            missing.append(name)
        for obj in public_objects(module):
            target = getattr(module, obj)
            qualified = f"{name}.{obj}"
            home = f"{getattr(target, '__module__', name)}.{getattr(target, '__qualname__', obj)}"
            if qualified not in documented and home not in documented:
                missing.append(qualified)
    assert not missing, f"not in the API reference: {missing}"


def test_math_is_mathml_without_scripts_or_network():
    pages = list(HTML.rglob("*.html"))
    assert len(pages) > 20
    derivation = (HTML / "derivations" / "harmonic.html").read_text(encoding="utf-8")
    assert derivation.count("<math") >= 10 and 'display="block"' in derivation
    for page in pages:
        text = page.read_text(encoding="utf-8")
        assert not re.search(r"<script[^>]+src=\"https?://", text), page
        assert "mathjax" not in text.lower(), page
        body = re.sub(r"<math\b.*?</math>|<pre.*?</pre>|<code.*?</code>|<script.*?</script>",
                      "", text, flags=re.S)
        assert "\\frac" not in body and "\\left" not in body, page


def test_gallery_examples_ran():
    examples = sorted((ROOT / "examples" / "gallery").glob("plot_*.py"))
    assert 3 <= len(examples) <= 6
    for example in examples:
        page = (HTML / "gallery" / f"{example.stem}.html").read_text(encoding="utf-8")
        assert "sphx-glr-single-img" in page or "sphx-glr-multi-img" in page, example.name
        assert "sphx-glr-script-out" in page, example.name  # printed output was captured
