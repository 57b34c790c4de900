"""`--set` overrides: copy-on-write, the input deck is never modified."""

import copy
from pathlib import Path

import pytest

from geardyn.deck import apply_overrides, load_raw

EX = Path(__file__).resolve().parents[1] / "examples" / "draca2006"


def test_overrides_do_not_touch_the_input():
    raw = load_raw(EX / "benchmark.toml")
    before = copy.deepcopy(raw)
    out = apply_overrides(raw, ["bearings.*.scale=3", "shafts.*.sections.*.length='90 mm'",
                                "meshes.m34.ste.0.amplitude='2 um'", "name='x'"])
    assert raw == before
    assert all(b["scale"] == 3 for b in out["bearings"].values())
    assert all(s["sections"][0]["length"] == "90 mm" for s in out["shafts"].values())
    assert out["meshes"]["m34"]["ste"][0]["amplitude"] == "2 um"
    assert out["name"] == "x"
    # untouched tables are shared, touched ones are new objects
    assert out["materials"] is raw["materials"]
    assert out["bearings"] is not raw["bearings"]


def test_set_creates_a_table_the_schema_has_but_not_a_missing_entry():
    """--set may name a table the deck leaves out when the schema has one there (a mesh's
    ltca options, the loads table; with a wildcard, in every entry); a missing entry of a
    named table (a bearing that does not exist) or a misspelt table is still refused with
    the names that are there."""
    import pytest

    from geardyn.deck import DeckError, parse_deck

    raw = load_raw(EX / "benchmark-consistent.toml")
    out = apply_overrides(raw, ["meshes.*.ltca.slices=9", "loads.g2:y=500"])
    assert all(m["ltca"] == {"slices": 9} for m in out["meshes"].values())
    assert out["loads"] == {"g2:y": 500}
    assert "ltca" not in raw["meshes"]["m12"] and "loads" not in raw
    deck = parse_deck(out)
    assert deck.meshes["m12"].ltca.slices == 9 and deck.loads == {"g2:y": 500.0}
    with pytest.raises(DeckError, match="no 'b77' in the deck"):
        apply_overrides(raw, ["bearings.b77.scale=2"])
    with pytest.raises(DeckError, match="no 'ltcaa' in the deck"):
        apply_overrides(raw, ["meshes.m12.ltcaa.slices=2"])


@pytest.mark.parametrize("value", [1.5, -0.0, 3, True, "72 deg", 0.1 + 0.2, 1e-300,
                                   [1.0, 2], (3.0, "x"), {"a": 1.0, 2: [0.5]},
                                   float("inf")])
def test_apply_values_is_the_set_text_read_back(value):
    """``apply_values`` (a study variant's values as read) gives the deck dict that the
    ``--set`` text of the same value gives (geardyn.studies.evaluate.toml_inline, read
    back by apply_overrides): floats by repr round-trip exactly, tuples read as lists."""
    import numpy as np

    from geardyn.deck import apply_overrides, apply_values
    from geardyn.studies.evaluate import toml_inline

    raw = {"bearings": {"b1": {"scale": 1.0}, "b2": {"scale": 2.0}}}
    for path in ("bearings.b1.scale", "bearings.*.scale"):
        a = apply_values(raw, [(path, value)])
        b = apply_overrides(raw, [f"{path}={toml_inline(value)}"])
        assert repr(a) == repr(b)
    assert raw == {"bearings": {"b1": {"scale": 1.0}, "b2": {"scale": 2.0}}}  # untouched
    if isinstance(value, float):  # numpy's floats as Python floats, as the text gives
        assert repr(apply_values(raw, [("bearings.b1.scale", np.float64(value))])) == \
            repr(apply_values(raw, [("bearings.b1.scale", value)]))
