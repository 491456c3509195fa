"""config/README.md is the config reference generated from workflow/schemas/config.schema.yaml, and up to date."""
import copy
import importlib.util
import re
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]

SCRIPT = REPO / "workflow" / "schemas" / "config_reference.py"
README = REPO / "config" / "README.md"


@pytest.fixture(scope="module")
def ref():
    # workflow/ is not a package (Snakemake loads it as files): import the generator by path
    spec = importlib.util.spec_from_file_location("config_reference", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def schema():
    return yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())


@pytest.fixture(scope="module")
def text(ref, schema):
    return ref.render(schema)


def row(text, key):
    """The table row of one key (its dotted path)."""
    rows = [ln for ln in text.splitlines() if ln.startswith(f"| `{key}` |")]
    assert len(rows) == 1, (key, rows)
    return rows[0]


def test_readme_is_up_to_date(ref, text):
    assert README.read_text() == text, (
        f"config/README.md is out of date with the schema; regenerate it: cd {REPO} && {ref.COMMAND}")
    assert ref.COMMAND in text.splitlines()[0] and "config.schema.yaml" in text.splitlines()[0]


def test_every_top_level_section_appears(schema, text):
    sections = re.findall(r"^## `([^`]+)`\n(.*?)(?=^## )", text, flags=re.M | re.S)
    assert [key for key, _ in sections] == list(schema["properties"])
    for key, body in sections:  # each section's table starts with the key itself
        assert f"| `{key}` |" in body and f"| `{key}." not in body.split(f"| `{key}` |")[0], key


def test_enum_range_default_and_description_of_real_keys(schema, text):
    # an enum in a shared parameter set (forced_box_params, under Definitions)
    enum = schema["definitions"]["forced_box_params"]["properties"]["forcing_length"]["enum"]
    assert all(f"`{v}`" in row(text, "forcing_length") for v in enum)
    # a target: range, default and description
    target = schema["properties"]["targets"]["properties"]["taylor_green_decay_rel"]
    line = row(text, "targets.taylor_green_decay_rel")
    assert "> 0" in line and f"`{target['default']}`" in line and target["description"] in line
    # a key without a description gets its type and constraints only
    assert row(text, "targets.taylor_green_re").endswith("| number | > 0 | `100` |  |")
    # a map whose entries follow a definition links to it; required keys of its entries say so
    assert "map of `<name>` → [solver_overrides](#solver_overrides)" in row(text, "validation.variants")
    assert "| required |" in row(text, "forced.runs.<name>.role")


def test_render_is_deterministic(ref, schema, text):
    before = copy.deepcopy(schema)
    assert ref.render(schema) == text and schema == before  # same text, schema left as it was
    assert ref.render(yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())) == text


def test_no_description_is_cut_by_an_unquoted_comma():
    """In a YAML flow mapping `{description: a, b, type: ...}` the text after the comma becomes a key without a
    value: the schema must have none (only `default: null` may be empty)."""
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    stray = []

    def walk(node, path):
        if isinstance(node, dict):
            for key, value in node.items():
                if value is None and key != "default":
                    stray.append(f"{path}/{key}")
                walk(value, f"{path}/{key}")
        elif isinstance(node, list):
            for item in node:
                walk(item, path)

    walk(schema, "")
    assert not stray, f"keys without a value (quote the description): {stray}"
