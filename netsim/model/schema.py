"""The JSON Schema (draft 2020-12) of the netlist format, generated from the engine's own tables.

Nothing here is written twice: element types, their parameters and units come from the
component library (`netsim.model.library.element_types`), parts and their ports from
`components/parts/`, waveform shapes and their keys from `netsim.model.sources.SHAPES`, top-level
keys from `netsim.model.netlist.TOP_KEYS`, transient fields and methods from `netsim.model.analyses`, and
the frequency-domain fields from `netsim.model.freq_spec`. So the schema cannot drift from what
netsim accepts; `netsim schema` prints it, and ``netsim/netlist.schema.json`` is the same
text checked in for editors (a test keeps the two equal). In a netlist::

    # yaml-language-server: $schema=netlist.schema.json

The schema checks structure (names, keys, types); units, dimensions and expressions are
checked by `netsim check`.
"""
from __future__ import annotations

import json
import os

from .probes import probe_pattern

DRAFT = "https://json-schema.org/draft/2020-12/schema"
SCHEMA_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "netlist.schema.json")
# ground and gnd in any letter case (GND, Ground), and 0, are the reference node
GROUND = {"anyOf": [{"type": "string", "pattern": "^\\s*([Gg][Rr][Oo][Uu][Nn][Dd]|[Gg][Nn][Dd]|0)\\s*$"},
                   {"const": 0}], "description": "ground: ground or gnd in any case, or 0"}
_VALUE = {"$ref": "#/$defs/value"}
_SCALE_PAIR = {"type": "object", "properties": {"across": _VALUE, "through": _VALUE},
               "additionalProperties": False}
_NAME = {"anyOf": [{"type": "string", "minLength": 1}, {"type": "integer"}]}


def _defs() -> dict:
    """The shared definitions: value, node, nodes, probe, waveform."""
    return {
        "value": {
            "description": "a number (SI), a value with units (\"400 N/m\", \"25 mm\") or an"
                           " expression over earlier parameters (\"2*pi*speed\", \"k1/2\")",
            "anyOf": [{"type": "number"}, {"type": "string", "minLength": 1}],
        },
        "node": {"description": "a node name; ground, gnd and 0 are the reference node",
                 "anyOf": [{"type": "string", "minLength": 1}, {"type": "integer"}]},
        "nodes": {"type": "array", "items": {"$ref": "#/$defs/node"}, "minItems": 2, "maxItems": 2,
                  "description": "[p, n]: the through variable is positive from p to n"},
        "probe": {"type": "string", "pattern": probe_pattern(),
                  "description": "v(node), x(node), a(node), f(element), i(element), or a"
                                 " difference such as v(a,b) (quote it in a flow list)"},
        "waveform": _waveform(),
    }


def _key_schema(role: str) -> dict:
    """The schema of one waveform key by its role in `netsim.model.sources.SHAPES`."""
    if role == "points":
        pair = {"type": "array", "items": _VALUE, "minItems": 2, "maxItems": 2}
        return {"type": "array", "items": pair, "minItems": 1,
                "description": "[[t, value], ...], times not decreasing"}
    if role == "file":
        return {"type": "string", "minLength": 1, "description": "CSV file, relative to the netlist"}
    if role == "column":
        return {**_NAME, "description": "a header column of the table"}
    return {**_VALUE, "description": role}


def _waveform() -> dict:
    """A number (constant) or a mapping with `shape:` and that shape's keys."""
    from .sources import COMMON, SHAPES

    branches = []
    for shape, keys in SHAPES.items():
        props = {"shape": {"const": shape}}
        props.update({k: _key_schema(role) for k, (role, _) in keys.items()})
        if "gain" in COMMON:
            props["gain"] = {**_VALUE, "description": "a factor; its unit converts the waveform's"
                             " unit to the source's"}
        if "derivative" in COMMON:
            props["derivative"] = {"enum": [0, 1, 2], "description": "use this exact time"
                                   " derivative of the waveform"}
        required = ["shape"] + [k for k, (_, d) in keys.items()
                                if d is None and not (shape == "table" and k != "file")]
        branches.append({"if": {"properties": {"shape": {"const": shape}}, "required": ["shape"]},
                         "then": {"properties": props, "required": required,
                                  "additionalProperties": False}})
    mapping = {"type": "object", "required": ["shape"],
               "properties": {"shape": {"enum": list(SHAPES)}}, "allOf": branches}
    return {"description": "a number or value (constant), or a mapping with shape: "
                           + ", ".join(SHAPES),
            "anyOf": [_VALUE, mapping]}


def _element_branch(et) -> dict:
    """The `if type == NAME then ...` branch of one element type of the library."""
    props = {"type": {"const": et.name}, "domain": {"const": et.domain}}
    if et.couples:                  # a coupling of two elements by name (mutual inductance)
        props.pop("domain")
        props[et.couples] = {"type": "array", "minItems": 2, "maxItems": 2,
                             "items": {"type": "string"},
                             "description": "the two elements it couples, as [L1, L2]"}
        props[et.param] = {**_VALUE, "description": f"coupling coefficient, 0 < |{et.param}| <= 1"}
        return {"if": {"properties": {"type": {"const": et.name}}, "required": ["type"]},
                "then": {"properties": props, "required": ["type", et.couples, et.param],
                         "additionalProperties": False,
                         "description": f"{et.name}: couples two {et.domain} T-kind elements"}}
    if len(et.ports) > 1:           # a coupler: two nodes per port
        props.pop("domain")
        n = len(et.terminals)
        props["nodes"] = {"type": "array", "minItems": n, "maxItems": n,
                          "items": {"$ref": "#/$defs/node"},
                          "description": ", ".join(f"port {pt.name} ({pt.domain}):"
                                                   f" [{', '.join(pt.nodes)}]" for pt in et.ports)}
    elif et.grounded:
        props["nodes"] = {"type": "array", "minItems": 1, "maxItems": 2,
                          "prefixItems": [{"$ref": "#/$defs/node"}, GROUND],
                          "description": "[node] or [node, ground]: referenced to the inertial frame"}
    else:
        props["nodes"] = {"$ref": "#/$defs/nodes"}
    if et.params:                   # several parameters (a switched element, B2)
        return _params_branch(et, props)
    if et.param:
        props[et.param] = {**_VALUE, "description": f"{et.param} in {et.unit} (or any unit of"
                           " that dimension)"}
        key = et.param
    else:
        props["waveform"] = {"$ref": "#/$defs/waveform",
                             "description": f"what the source imposes, in {et.unit}"}
        key = "waveform"
    then = {"properties": props, "required": ["type", "nodes", key],
            "additionalProperties": False,
            "description": f"{et.name}: {et.domain}, kind {et.kind}"}
    if et.law:                      # a law may stand for the parameter (B1): one or the other
        props[et.law] = _law_key(et)
        then["required"] = ["type", "nodes"]
        then["oneOf"] = [{"required": [key]}, {"required": [et.law]}]
    if not et.param and not et.derivative:      # a source: a waveform, or a control and a gain
        from .controlled import can_be_controlled

        props["control"] = {"$ref": "#/$defs/probe",
                            "description": "the across or through probe whose value, times"
                                           " gain, the source imposes"}
        props["gain"] = {**_VALUE, "description": f"{et.unit} per unit of the control probe"}
        if et.control:
            props.pop("waveform")
            then["required"] = ["type", "nodes", "control", "gain"]
        elif can_be_controlled(et):
            then["required"] = ["type", "nodes"]
            then["oneOf"] = [{"required": ["waveform"]}, {"required": ["control", "gain"]}]
    return {"if": {"properties": {"type": {"const": et.name}}, "required": ["type"]},
            "then": then}


def _law_key(et) -> dict:
    """The schema of a type's law key (B1): an expression in the variable its kind's law is of."""
    from .kinds import KINDS
    from .library import domains

    kind, dom = KINDS[et.kind], domains()[et.domain]
    var = {"x": dom.integral, "v": dom.across}[kind.law_of]
    gives = dom.through if kind.law_gives == "through" else dom.through_integral
    return {"type": "string", "minLength": 1,
            "description": f"in place of {et.param}: a law giving the {gives['quantity']}"
                           f" ({gives['unit']}), an expression in {kind.law_of}, the"
                           f" {var['quantity']} ({var['unit']})"}


def _params_branch(et, props: dict) -> dict:
    """The branch of a type of several parameters (`parameters:` in the library, B2): each
    one a value, a waveform or a word; required ones required; the keys of a model (`for:`)
    allowed only with that model."""
    word = next((n for n, ps in et.params if "word" in ps), None)
    required = ["type", "nodes"]
    for name, ps in et.params:
        unit = str(ps.get("unit", "")) or "1"
        if "word" in ps:
            props[name] = {"enum": [str(w) for w in ps["word"]],
                           "description": f"default {ps.get('default', ps['word'][0])}"}
            continue
        if ps.get("waveform"):
            props[name] = {"$ref": "#/$defs/waveform", "description": f"a waveform in {unit}"}
        else:
            default = (f"default {ps['default']}" if "default" in ps else
                       f"default: {ps['same_as']}" if "same_as" in ps else "required")
            props[name] = {**_VALUE, "description": f"{name} in {unit} ({default})"}
        if ps.get("required") and "for" not in ps:
            required.append(name)
    then = {"properties": props, "required": required, "additionalProperties": False,
            "description": f"{et.name}: {et.domain}, kind {et.kind}"}
    if word is not None:
        then["allOf"] = [_model_branch(et, word, w) for w in dict(et.params)[word]["word"]]
    return {"if": {"properties": {"type": {"const": et.name}}, "required": ["type"]},
            "then": then}


def _model_branch(et, word: str, value) -> dict:
    """With `word: value` (or without `word`, for its default), that model's required keys
    are required and every other model's keys are absent."""
    spec = dict(et.params)[word]
    cond = {"properties": {word: {"const": value}}, "required": [word]}
    if str(spec.get("default", spec["word"][0])) == str(value):
        cond = {"anyOf": [cond, {"not": {"required": [word]}}]}
    own = [n for n, ps in et.params if ps.get("for") == value and ps.get("required")]
    other = [n for n, ps in et.params if "for" in ps and ps["for"] != value]
    then = {"required": own}
    if other:
        then["not"] = {"anyOf": [{"required": [n]} for n in other]}
    return {"if": cond, "then": then}


def _part_branch(name: str, part) -> dict:
    """The `if part == NAME then ...` branch of one part of `components/parts/`."""
    spec = part.spec
    ports = [str(p) for p in (spec.get("ports") or [])]
    pdefs = spec.get("parameters") or {}
    props = {"type": {"const": "part"}, "part": {"const": name}, "domain": {"type": "string"},
             "ports": {"type": "object", "properties": {p: {"$ref": "#/$defs/node"} for p in ports},
                       "required": ports, "additionalProperties": False}}
    props.update({str(k): {**_VALUE, "description": f"default {v}" if v is not None else "required"}
                  for k, v in pdefs.items()})
    required = ["type", "part", "ports"] + [str(k) for k, v in pdefs.items() if v is None]
    return {"if": {"properties": {"part": {"const": name}}, "required": ["part"]},
            "then": {"properties": props, "required": required, "additionalProperties": False}}


def _element() -> dict:
    """An element: one of the library's types, or a part instance."""
    from .library import element_types, parts

    types = element_types()
    branches = [_element_branch(et) for et in types.values()]
    lib = parts()
    part = {"properties": {"part": {"enum": list(lib)}}, "required": ["part", "ports"],
            "allOf": [_part_branch(n, p) for n, p in lib.items()]}
    branches.append({"if": {"properties": {"type": {"const": "part"}}, "required": ["type"]},
                     "then": part})
    return {"type": "object", "required": ["type"],
            "properties": {"type": {"enum": list(types) + ["part"]}}, "allOf": branches}


def _analyses() -> dict:
    """The `analyses:` mapping: transient, ac, transfer_function, modes, operating_point."""
    from .analyses import ANALYSES, METHODS, TRANSIENT_KEYS

    from .freq_spec import AC_KEYS, TF_KEYS
    special = {"method": {"enum": list(METHODS)},
               "initial": _initial(),
               "points": {"anyOf": [{"type": "integer", "minimum": 1}, {"type": "string"}],
                          "description": "per decade (20, or \"20 per decade\") or a total"
                                         " (\"200 total\")"},
               "input_as": {"enum": ["drive", "waveform"],
                            "description": "drive: what the source imposes (a displacement"
                                           " source's velocity); waveform: its waveform quantity"},
               "input": {**_NAME, "description": "a source element"},
               "output": {"$ref": "#/$defs/probe"},
               "outputs": {"anyOf": [{"$ref": "#/$defs/probe"},
                                     {"type": "array", "items": {"$ref": "#/$defs/probe"}}]}}

    def fields(keys, required=()):
        """An object of `keys` (values by `special`, else a value), nothing else."""
        obj = {"type": "object", "properties": {k: special.get(k, _VALUE) for k in keys},
               "additionalProperties": False}
        if required:
            obj["required"] = list(required)
        return obj

    empty = {"anyOf": [{"type": "null"}, {"const": True}]}
    table = {"transient": fields(TRANSIENT_KEYS, ("stop",)),
             "ac": {"anyOf": [empty, fields(AC_KEYS)]},
             "transfer_function": {"anyOf": [empty, fields(TF_KEYS)]},
             "modes": {"anyOf": [empty, fields(())]},
             "operating_point": {"anyOf": [empty, fields(())]}}
    return {"type": "object", "properties": {k: table.get(k, {}) for k in ANALYSES},
            "additionalProperties": False}


def _words(words) -> list:
    """Mode words for the schema; `on` and `off` also as the booleans a YAML 1.1 reader (an
    editor's) makes of them (netsim reads YAML 1.2's core schema: they stay words)."""
    out = list(words)
    return out + [w == "on" for w in ("on", "off") if w in out]


def _initial() -> dict:
    """A transient's `initial:`: probe values, switched elements' modes (``state(E)``) and
    ``equilibrium`` (the word alone, or a key beside the values)."""
    from .initial import EQUILIBRIUM
    from .switched import STATE_PATTERN, initial_words

    values = {"type": "object", "additionalProperties": _VALUE,
              "properties": {EQUILIBRIUM: {"type": "boolean",
                                           "description": "start from the operating point,"
                                                          " then apply the values given"}},
              "patternProperties": {STATE_PATTERN: {"enum": _words(initial_words()),
                                                    "description": "a switched element's mode"
                                                                   " at the start"}},
              "propertyNames": {"anyOf": [{"$ref": "#/$defs/probe"}, {"pattern": STATE_PATTERN},
                                          {"const": EQUILIBRIUM}]},
              "description": "initial state in probe syntax, {v(body): 0.1 m/s}; state(E):"
                             " MODE; equilibrium: true"}
    return {"anyOf": [{"const": EQUILIBRIUM, "description": "start from the operating point"},
                      values]}


def _top() -> dict:
    """The properties of the netlist document, one per key of `netsim.model.netlist.TOP_KEYS`."""
    from .library import domains
    from .netlist import RESERVED, TOP_KEYS, VERSIONS

    known = {
        "netsim": {"enum": list(VERSIONS), "description": "format version"},
        "name": {"type": "string", "pattern": r"^[A-Za-z0-9_][A-Za-z0-9_.+-]*$",
                 "description": "identifier; names the output files"},
        "title": {"type": "string"}, "description": {"type": "string"},
        "domain": {"enum": list(domains()), "description": "default domain of every element"},
        "parameters": {"type": "object", "additionalProperties": _VALUE,
                       "propertyNames": {"pattern": r"^[A-Za-z_][A-Za-z_0-9]*$",
                                         "not": {"enum": sorted(RESERVED)}},
                       "description": "evaluated in order; expressions may use earlier ones"},
        "elements": {"type": "object", "minProperties": 1,
                     "additionalProperties": {"$ref": "#/$defs/element"}},
        "analyses": _analyses(),
        "probes": {"type": "array", "items": {"$ref": "#/$defs/probe"}},
        "analog_of": {"type": "string", "description": "the netlist this one is the analog of"},
        "map": {"type": "object", "additionalProperties": _NAME,
                "description": "this netlist's probes, nodes or elements -> the other's"},
        "scale": {"anyOf": [_SCALE_PAIR, {
            "type": "object", "propertyNames": {"enum": sorted(domains())},
            "additionalProperties": _SCALE_PAIR,
            "description": "per converted domain: {translational: {across: .., through: ..}, ...}"}]},
    }
    missing = [k for k in TOP_KEYS if k not in known]
    if missing:  # a new top-level key in the engine must get its schema here (a test says so)
        raise KeyError(f"schema.py does not describe top-level key(s) {', '.join(missing)}")
    return {k: known[k] for k in TOP_KEYS}


def _default_domain() -> list:
    """`domain: D` is the default of every element without its own `domain:` (contract A1):
    such an element's type must be one of D's (or a part), as netsim checks it."""
    from .library import domains

    return [{"if": {"properties": {"domain": {"const": name}}, "required": ["domain"]},
             "then": {"properties": {"elements": {"additionalProperties": {"anyOf": [
                 {"required": ["domain"]},
                 {"properties": {"type": {"enum": list(dom.types) + ["part"]}}}]}}}}}
            for name, dom in domains().items()]


def schema() -> dict:
    """The JSON Schema (draft 2020-12) of a netlist, as a dict."""
    defs = _defs()
    defs["element"] = _element()
    return {
        "allOf": _default_domain(),
        "$schema": DRAFT,
        "$id": "urn:netsim:netlist:1",
        "title": "netsim netlist, format version 1",
        "description": "A network of mechanical or electrical elements for netsim; structure"
                       " only (units and expressions: netsim check).",
        "type": "object",
        "required": ["netsim", "elements"],
        "properties": _top(),
        "additionalProperties": False,
        "$defs": defs,
    }


def schema_text() -> str:
    """The schema as the JSON text `netsim schema` prints (stable: sorted keys, 2 spaces)."""
    return json.dumps(schema(), indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def write_schema_file(path: str = SCHEMA_FILE) -> str:
    """Regenerate ``netsim/netlist.schema.json`` (run after changing the library)."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(schema_text())
    return path


if __name__ == "__main__":  # python -m netsim.model.schema: regenerate the checked-in file
    print(write_schema_file())
