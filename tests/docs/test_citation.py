"""CITATION.cff is valid Citation File Format 1.2.0 (the schema's JSON, vendored in
tests/data/cff-schema-1.2.0.json), names this version, and cites the paper; an invalid file fails."""

import json

import blocks as B
import jsonschema
import pytest
import yaml

SCHEMA = json.loads((B.ROOT / "tests" / "data" / "cff-schema-1.2.0.json").read_text())


def validate(data):
    jsonschema.Draft7Validator(SCHEMA, format_checker=jsonschema.FormatChecker()).validate(data)


def test_citation_file_is_valid_cff():
    from importlib.metadata import version

    data = yaml.safe_load((B.ROOT / "CITATION.cff").read_text())
    validate(data)
    assert data["cff-version"] == "1.2.0" and data["version"] == version("ffsm") and data["license"] == "BSD-3-Clause"
    (paper,) = data["references"]
    assert paper["type"] == "article" and paper["title"].startswith("Fixed-time control for free-floating space")
    assert [a["family-names"] for a in paper["authors"]] == ["Yan", "Cui", "Han"]


def test_an_invalid_citation_fails():
    data = yaml.safe_load((B.ROOT / "CITATION.cff").read_text())
    data["references"][0]["journal-name"] = "not a CFF key"
    with pytest.raises(jsonschema.ValidationError, match="journal-name"):
        validate(data)
    del data["references"][0]["journal-name"]
    data["date-released"] = "18 December 2026"
    with pytest.raises(jsonschema.ValidationError):
        validate(data)
