# The type stubs (python/photonmap.pyi) list every render option of the table, and every
# function has a docstring that help() shows.
import ast
import pathlib

import photonmap
from conftest import SOURCE_DIR

STUBS = ast.parse((SOURCE_DIR / "python" / "photonmap.pyi").read_text())


def stub_keywords(name):
    for node in STUBS.body:
        if isinstance(node, ast.FunctionDef) and node.name == name:
            return [a.arg for a in node.args.kwonlyargs]
    raise AssertionError(name + " is not in the stubs")


def test_stubs_list_every_option():
    keywords = [o["keyword"] for o in photonmap.options()]
    assert stub_keywords("render") == ["progress"] + keywords
    assert stub_keywords("trace_photons") == keywords


def test_stubs_name_every_public_function_and_class():
    stubbed = {n.name for n in STUBS.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(photonmap) if not n.startswith("_")}
    assert public == stubbed


def test_everything_has_a_docstring():
    for name in ("load", "render", "trace_photons", "read", "write", "compare", "options"):
        assert len(getattr(photonmap, name).__doc__) > 80, name
    for name in ("estimate", "nearest"):
        assert len(getattr(photonmap.PhotonMap, name).__doc__) > 80, name
    assert "caustic_photons (int in [0, 2147483648])" in photonmap.render.__doc__
