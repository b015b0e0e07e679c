"""Every front end offers the registry's set (issue 18): the kinds, their parameters and the
number types of qsmf/registry, printed by qsmf-registry-list from the one table, against what the
Python module and qsmf-filter accept. Each (kind, number type) the registry has is offered by
both and gives the same bits; each it has not is refused by both; neither offers a filter the
registry does not have. A kind added to the registry and not to a front end fails here.
"""
import json
import os
import re
import subprocess
import warnings

import numpy as np
import pytest

import qsmf
from conftest import env_path
from test_cli import bits, parse, samples, text_of

# A valid value for every parameter name the registry has (a new name must be added here).
EXAMPLE = {"F": 200.0, "alpha": 4.0, "T": 0.001, "cutoff": 20.0, "window": 7,
           "min_cutoff": 2.0, "beta": 0.05, "d_cutoff": 1.5, "ratio": 3e4, "gate": 0.5, "F_start": 200.0,
           "F_min": 20.0, "F_max": 2e4, "ladder": 2.0, "memory_s": 0.05, "margin": 0.1,
           "objective": 0, "adapt_alpha": 0, "search": 0}
# A choice (the registry's "choice": the names of 0, 1 and 2) as Python takes it: a name, or for a
# yes/no choice a bool.
def python_choice(p, v):
    return bool(v) if p["choice"] == ["no", "yes"] else p["choice"][v]


def registry():
    out = subprocess.run([env_path("QSMF_REGISTRY_LIST")], capture_output=True, text=True,
                         check=True, timeout=60).stdout
    return json.loads(out)


KINDS = registry()
CASES = [(k, t) for k in KINDS for t in k["types"]]


def function_of(kind):
    return qsmf.filter if kind["identifier"] == "qsmf" else getattr(qsmf, kind["identifier"])


def test_python_offers_exactly_the_registry_kinds():
    # The filter functions of qsmf's public API: each one of the registry's kinds, none else.
    non_filters = {"decode", "read_candump", "tune", "validate"}
    functions = {n for n in qsmf.__all__ if n[0].islower() and n not in non_filters
                 and callable(getattr(qsmf, n))}
    want = {"filter" if k["identifier"] == "qsmf" else k["identifier"] for k in KINDS}
    assert functions == want


def test_qsmf_filter_offers_exactly_the_registry_kinds_and_types(cli):
    rc, _, err = cli(["--filter", "no-such-filter", "--T", "0.001"], "")
    assert rc == 2
    listed = re.search(r"\(choose (.*)\)", err).group(1)
    assert re.split(r", | or ", listed) == [k["name"] for k in KINDS]
    rc, _, err = cli(["--type", "int", "--F", "1", "--alpha", "1", "--T", "1"], "")
    assert rc == 2
    listed = re.search(r"\(choose (.*)\)", err).group(1)
    assert re.split(r", | or ", listed) == [t["name"] for t in KINDS[0]["types"]]
    rc, out, _ = cli(["--help"], "")
    for k in KINDS:
        assert k["name"] in out
        for p in k["params"]:
            assert p["option"] in out, p["option"]


@pytest.mark.parametrize("kind,ntype", CASES,
                         ids=[f"{k['name']}-{t['name']}" for k, t in CASES])
def test_every_kind_and_type_in_both_front_ends(cli, kind, ntype):
    for p in kind["params"]:
        assert p["name"] in EXAMPLE, f"no example value for the registry's parameter {p['name']}"
    options = ["--filter", kind["name"], "--type", ntype["name"]]
    keywords = {}
    for p in kind["params"]:
        v = EXAMPLE[p["name"]]
        if p["choice"]:
            options += [p["option"], p["choice"][v]]
            keywords[p["name"]] = python_choice(p, v)
            continue
        options += [p["option"], str(int(v)) if p["integer"] else repr(v)]
        keywords[p["name"]] = v
    u = samples(ntype["dtype"])
    rc, out, err = cli(options, text_of(u))
    fn = function_of(kind)
    if not ntype["has_version"]:
        assert rc == 2 and "not available" in err, err
        with pytest.raises(ValueError, match="no fixed-point version"):
            fn(u, dtype=ntype["dtype"], **keywords)
        return
    assert rc == 0, err
    want1, want2 = parse(out, ntype["dtype"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the rejected-sample warning: test_cli checks it
        x1, x2 = fn(u, dtype=ntype["dtype"], **keywords)
    assert np.array_equal(bits(x1), bits(want1)) and np.array_equal(bits(x2), bits(want2))


def test_a_default_is_the_same_in_both(cli):
    # The 1€ filter's defaults come from the registry in both front ends.
    u = samples("float64")
    rc, out, err = cli(["--filter", "one-euro", "--T", "0.001"], text_of(u))
    assert rc == 0, err
    want1, _ = parse(out, "float64")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        x1, _ = qsmf.one_euro(u, 0.001)
    assert np.array_equal(bits(x1), bits(want1))
