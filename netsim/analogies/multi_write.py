"""The text of a multi-domain analog (`netsim.analogies.multi`): a normal netlist with
`analog_of`, a probe-to-probe `map` and a per-domain `scale`, so that `netsim compare`
needs nothing more."""
from __future__ import annotations

import json
import os

from ..model.library import analogies, domains
from .tables import number_text, ratio_text
from .yamltext import flow, node_text, parameter_lines

ELECTRICAL = "electrical"


def scale_text(d, domain: str) -> str:
    """`{across: .., through: ..}` of one converted domain: the analog's value times it is
    the source's (across x 1, through x S, each in the units it converts)."""
    elec = domains()[ELECTRICAL]
    src = domains()[domain]
    swap = d.analogy == "impedance"
    e_across = (elec.through if swap else elec.across)["unit"]
    e_through = (elec.across if swap else elec.through)["unit"]
    S = d.scales[domain]
    return (f"{{across: 1 {ratio_text(src.across['unit'], e_across)},"
            f" through: {number_text(S)} {ratio_text(src.through['unit'], e_through)}}}")


def dual_name_multi(name: str, analogy: str, scales: dict) -> str:
    """NAME_ANALOGY, with _sS for one scale other than 1, or _DOMAINs for each domain whose
    scale is not 1 when they differ (`dcm_mobility_rotational100`)."""
    vals = set(scales.values())
    if vals == {1.0}:
        return f"{name}_{analogy}"
    if len(vals) == 1:
        return f"{name}_{analogy}_s{vals.pop():g}"
    return f"{name}_{analogy}_" + "_".join(f"{k}{v:g}" for k, v in scales.items() if v != 1)


def write_multi(d, out_path: str | None) -> str:
    """The analog as netlist text (readable, commented)."""
    src = d.source
    base = os.path.dirname(os.path.abspath(out_path)) if out_path else os.getcwd()
    rel = os.path.relpath(os.path.abspath(src.file), base) if not src.file.startswith("<") else src.file
    title = analogies()[d.analogy]["title"]
    scales = ", ".join(f"{k} S = {v:g}" for k, v in d.scales.items())
    L = [f"# {title} of {src.name} ({rel}), written by `netsim dual`.",
         f"# Converted into electrical: {scales}; each element says which element of"
         f" {src.name} it stands for."]
    if d.faces:
        L.append("# Nodes DOMAIN_mK are the meshes of that domain's part of the source network:")
        L += [f"#   {n}: inside {', '.join(v)}" for n, v in d.faces.items()]
    L += ["netsim: 1", f"name: {dual_name_multi(src.name, d.analogy, d.scales)}",
          f"title: {json.dumps(f'{src.title} — {d.analogy} analog', ensure_ascii=False)}",
          f"domain: {ELECTRICAL}", f"analog_of: {json.dumps(rel)}"]
    L += parameter_lines(src)
    L.append("elements:")
    for ae in d.elements:
        fields = [f"type: {ae.type}"]
        if ae.nodes:
            fields.append(f"nodes: [{', '.join(node_text(n) for n in ae.nodes)}]")
        for k, v in ae.fields.items():
            if k == "waveform" and isinstance(v, dict) and v.get("shape") == "table" and "file" in v:
                v = {**v, "file": os.path.relpath(os.path.join(src.base_dir, str(v["file"])), base)}
            fields.append(f"{k}: {flow(v)}")
        L.append(f"  {ae.name}: {{{', '.join(fields)}}}   # from {ae.origin}")
    L.append("map:                        # this netlist's probes -> the source's")
    L += [f"  {json.dumps(v)}: {json.dumps(k)}" for k, v in d.probe_map.items()]
    L.append("scale:                      # per converted domain: this value x scale = the source's")
    L += [f"  {k}: {scale_text(d, k)}" for k in d.scales]
    tr = (src.doc.get("analyses") or {}).get("transient")
    if tr is not None:
        fields = {k: v for k, v in tr.items() if k != "initial"}
        if d.initial:
            fields["initial"] = d.initial
        L.append("analyses:")
        L.append(f"  transient: {flow(fields)}")
    L.append("probes:")
    L += [f"  - {json.dumps(v)}" for v in d.probe_map.values()]
    return "\n".join(L) + "\n"

