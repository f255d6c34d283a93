"""The keyword settings of gearpair.study and gearpair.sweep are the rows of
the study crate's settings tables: the stub's signatures
(gearpair/__init__.pyi) list them in order with the defaults of
_native.STUDY_DEFAULTS and SWEEP_DEFAULTS, and a keyword no row has is a
TypeError, as for any Python function."""

import ast
import pathlib

import pytest

import gearpair
from gearpair import _native

# The front ends' own keywords, beside the tables' settings.
FRONT = {"client", "progress", "params", "out", "command", "linear_only"}


def stub_keywords(name):
    tree = ast.parse((pathlib.Path(gearpair.__file__).parent / "__init__.pyi").read_text())
    fn = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == name)
    return {a.arg: ast.literal_eval(d) for a, d in zip(fn.args.kwonlyargs, fn.args.kw_defaults)}


@pytest.mark.parametrize("name,defaults", [("study", _native.STUDY_DEFAULTS), ("sweep", _native.SWEEP_DEFAULTS)])
def test_the_stub_lists_every_setting_with_its_default(name, defaults):
    settings = {k: v for k, v in stub_keywords(name).items() if k not in FRONT}
    assert list(settings) == list(defaults)
    for k, v in settings.items():
        if v is not None:  # None: unset, and the defaults say what that means
            assert v == defaults[k], k


@pytest.mark.parametrize("fn", [gearpair.study, gearpair.sweep])
def test_a_keyword_no_setting_has_is_a_type_error(fn):
    with pytest.raises(TypeError, match="got an unexpected keyword argument 'realisation'"):
        fn(progress=False, realisation=3)
    with pytest.raises(TypeError, match="realisations takes a whole number"):
        fn(progress=False, realisations="many")
