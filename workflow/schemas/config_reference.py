"""Markdown reference of the workflow configuration, generated from config.schema.yaml (config/README.md).

    .venv/bin/python workflow/schemas/config_reference.py > config/README.md

workflow/ is not a Python package (no __init__.py, Snakemake loads it as files), so this runs as a script;
tests/workflow/test_config_reference.py imports it by path and checks config/README.md is up to date.
"""
import json
import sys
from pathlib import Path

import yaml

SCHEMA_FILE = Path(__file__).resolve().with_name("config.schema.yaml")
COMMAND = ".venv/bin/python workflow/schemas/config_reference.py > config/README.md"

PROFILES = """\
The profiles in this directory (`snakemake --configfile config/<profile>.yaml`; a `--configfile` replaces
`config.yaml` rather than merging with it, `--config key=value` overrides single keys of whichever profile is used):

- `config.yaml`: the default profile (no `--configfile`), every study at laptop scale (about 90 minutes with
  `snakemake --cores 2`, budget 75; README has the measured timings).
- `smoke.yaml`: the CI profile, the whole DAG at toy size in about 3 minutes on 2 cores; its numbers are not
  converged and the report says the targets fail.
- `workstation.yaml`: `extends: config.yaml` (mappings laid over it key by key, lists and numbers replaced) plus
  what the default cannot afford, overnight on 2 cores (about 6 h).
- `thesis.yaml`: the full factorial of the chapter 2 choices over long resolution ladders, for a cluster
  (`snakemake --profile workflow/profiles/<cluster> --configfile config/thesis.yaml`; about 10^3 CPU hours).

Every key, its type, allowed values and default follow, one section per top-level key; `<name>` stands for a
name you choose (the entries of a map). Parameter sets that several keys share are described once, under
[Definitions](#definitions); what the solver keys mean: `docs/interfaces.md`."""

BOUNDS = (("minimum", "≥"), ("exclusiveMinimum", ">"), ("maximum", "≤"), ("exclusiveMaximum", "<"))


def load_schema(path=SCHEMA_FILE):
    return yaml.safe_load(Path(path).read_text())


def _value(v):
    return f"`{v}`" if isinstance(v, str) and v else f"`{json.dumps(v, ensure_ascii=False)}`"


def _cell(text):
    return " ".join(str(text).split()).replace("|", "\\|")


def _is_group(d):
    """A key group: a plain map key -> schema (a YAML anchor merged into parameter sets), not a schema itself."""
    return isinstance(d, dict) and bool(d) and "type" not in d and all(isinstance(v, dict) for v in d.values())


class _Renderer:
    def __init__(self, schema):
        self.schema = schema
        self.defs = schema.get("definitions", {})

    def resolve(self, node):
        """(node with its $ref merged in (siblings win), name of the definition when it is linked, not inlined)."""
        while isinstance(node, dict) and "$ref" in node:
            parts = node["$ref"].lstrip("#/").split("/")
            target = self.schema
            for p in parts:
                target = target[p]
            rest = {k: v for k, v in node.items() if k != "$ref"}
            if "properties" in target and parts[0] == "definitions" and len(parts) == 2:
                return {**target, **rest}, parts[1]
            node = {**target, **rest}
        return node, None

    def type_of(self, node):
        node, link = self.resolve(node)
        if link:
            return f"[{link}](#{link})"
        alts = node.get("oneOf") or node.get("anyOf")
        if alts:
            return " or ".join(self.type_of(a) for a in alts)
        kind = node.get("type", "")
        kind = " or ".join(kind) if isinstance(kind, list) else kind
        if kind == "array" and "items" in node:
            return f"array of {self.type_of(node['items'])}"
        if kind == "object" and isinstance(node.get("additionalProperties"), dict):
            return f"map of `<name>` → {self.type_of(node['additionalProperties'])}"
        return kind

    def allowed_of(self, node):
        node, link = self.resolve(node)
        if link:
            return []
        out = []
        for alt in node.get("oneOf") or node.get("anyOf") or []:
            out += self.allowed_of(alt)
        if "enum" in node:
            out.append("one of " + ", ".join(_value(v) for v in node["enum"]))
        bounds = [f"{sign} {node[k]}" for k, sign in BOUNDS if k in node]
        if bounds:
            out.append(", ".join(bounds))
        if "pattern" in node:
            out.append(f"pattern `{node['pattern']}`")
        if node.get("minLength") == 1:
            out.append("non-empty")
        lo, hi = node.get("minItems", node.get("minProperties")), node.get("maxItems")
        if lo is not None and lo == hi:
            out.append(f"exactly {lo} entries")
        else:
            out += [f"at least {lo} entr{'y' if lo == 1 else 'ies'}"] if lo is not None else []
            out += [f"at most {hi} entries"] if hi is not None else []
        if node.get("uniqueItems"):
            out.append("unique")
        if "items" in node:
            out += [f"each {a}" for a in self.allowed_of(node["items"])]
        if "propertyNames" in node:
            out += [f"names: {a}" for a in self.allowed_of(node["propertyNames"])]
        return out

    def rows(self, path, node, required=False):
        """Table rows of one key and everything under it: | key | type | allowed | default | description |."""
        node, link = self.resolve(node)
        default = _value(node["default"]) if "default" in node else ("required" if required else "")
        desc = node.get("description", "")
        if link:  # a shared parameter set: a link to its section under Definitions
            return [[f"`{path}`", f"[{link}](#{link})", "", default, desc]]
        out = [[f"`{path}`", self.type_of(node), "; ".join(self.allowed_of(node)), default, desc]]
        req = node.get("required", [])
        for key, child in node.get("properties", {}).items():
            out += self.rows(f"{path}.{key}", child, key in req)
        # map entries and array items: their own row only when it says more than the parent's type does
        for suffix, sub in ((".<name>", node.get("additionalProperties")), ("[]", node.get("items"))):
            resolved, sub_link = self.resolve(sub) if isinstance(sub, dict) else (None, None)
            if resolved is None or sub_link:
                continue
            sub_rows = self.rows(path + suffix, sub)
            if "properties" in resolved:
                out += sub_rows[1:] if not sub_rows[0][4] else sub_rows
            elif suffix == ".<name>":
                out += sub_rows
        return out

    @staticmethod
    def table(rows):
        lines = ["| Key | Type | Allowed | Default | Description |", "| --- | --- | --- | --- | --- |"]
        return lines + ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]

    def definition(self, name, d):
        out = [f"### `{name}`", ""]
        if _is_group(d):
            out += ["Key group merged (YAML `<<:`) into the parameter sets that list it.", ""]
            return out + self.table([r for k, v in d.items() for r in self.rows(k, v)]) + [""]
        if d.get("description"):
            out += [" ".join(d["description"].split()), ""]
        props, req = d.get("properties", {}), d.get("required", [])
        groups = [g for g, gd in self.defs.items() if g != name and _is_group(gd)
                  and all(props.get(k) == v for k, v in gd.items())]
        covered = {k for g in groups for k in self.defs[g]}
        if groups:
            links = " and ".join(f"[{g}](#{g})" for g in groups)
            rest = [k for k in props if k not in covered]
            out += [f"Every key of {links}" + (", plus:" if rest else "."), ""]
        rows = [r for k, v in props.items() if k not in covered for r in self.rows(k, v, k in req)]
        return out + (self.table(rows) + [""] if rows else [])

    def render(self):
        title = self.schema.get("title", "configuration")
        sections = list(self.schema.get("properties", {}))
        out = [f"_Generated from `workflow/schemas/config.schema.yaml`, do not edit; regenerate with `{COMMAND}`._",
               "", f"# {title}", "", PROFILES, "",
               "Sections: " + ", ".join(f"[`{k}`](#{k})" for k in sections) + ", [Definitions](#definitions).", ""]
        for key, node in self.schema.get("properties", {}).items():
            rows, desc = self.rows(key, node, key in self.schema.get("required", [])), ""
            if len(rows) > 1:  # a section's own description goes above its table
                desc, rows[0][4] = " ".join(rows[0][4].split()), ""
            out += [f"## `{key}`", ""] + ([desc, ""] if desc else []) + self.table(rows) + [""]
        out += ["## Definitions", ""]
        for name, d in self.defs.items():
            if _is_group(d) or "properties" in d:
                out += self.definition(name, d)
        return "\n".join(out).rstrip("\n") + "\n"


def render(schema: dict) -> str:
    """The Markdown reference of `schema` (a loaded config.schema.yaml): deterministic, in schema order."""
    return _Renderer(schema).render()


def main():
    sys.stdout.write(render(load_schema()))


if __name__ == "__main__":
    main()
