"""Malformed netlists through the command line: the contract's "Exit status and errors".

Every input error must exit with status 2 and print `FILE:LINE:COL: error: MESSAGE` on
stderr, at the line of the offending YAML node, never a Python traceback and never a CSV.
A singular network must exit with status 3 and say, in the user's terms, which nodes float
or which sources conflict.

Each case below is a complete netlist; the line (or lines) the error must point at carry
the marker `#<-` (for a singular network: the elements involved). All cases run once, in
parallel, in a session fixture (one `python -m netsim run` each); each test then checks its
own result.
"""
from __future__ import annotations

import concurrent.futures
import dataclasses
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import netsim_env

MARK = "#<-"


# ---------------------------------------------------------------- netlist building blocks
#
# A small valid network (rail driven by a velocity source, body mass on a spring || damper);
# each case replaces one block by a broken one, so every case differs from a good netlist
# by exactly one mistake.

BASE = {
    "head": (
        "netsim: 1\n"
        "name: errcase\n"
        "domain: translational\n"
    ),
    "parameters": (
        "parameters:\n"
        "  m1: 0.794 kg\n"
        "  k1: 400 N/m\n"
        "  b1: 57.53 N*s/m\n"
    ),
    "elements": (
        "elements:\n"
        "  M1: {type: mass, nodes: [body], m: m1}\n"
        "  K1: {type: spring, nodes: [rail, body], k: k1}\n"
        "  B1: {type: damper, nodes: [rail, body], b: b1}\n"
        "  Y:  {type: velocity_source, nodes: [rail, ground],\n"
        "       waveform: {shape: sine, amplitude: 0.1 m/s, frequency: 1 Hz}}\n"
    ),
    "analyses": (
        "analyses:\n"
        "  transient: {stop: 0.05 s, step: 10 ms}\n"
    ),
    "probes": "probes: [v(body), f(K1)]\n",
}
ORDER = ("head", "parameters", "elements", "analyses", "probes")


def net(**blocks) -> str:
    """The base netlist with some blocks replaced (a block given as "" is dropped)."""
    return "".join(blocks.get(k, BASE[k]) for k in ORDER)


def elements(*lines: str, keep=("M1", "K1", "B1", "Y")) -> str:
    """An `elements:` block: the base elements named in `keep`, then `lines`."""
    base = BASE["elements"].splitlines(keepends=True)[1:]
    kept, current = [], None
    for line in base:
        m = re.match(r"^  (\w+):", line)
        if m:
            current = m.group(1)
        if current in keep:
            kept.append(line)
    return "elements:\n" + "".join(kept) + "".join(line + "\n" for line in lines)


def marked_lines(text: str) -> set[int]:
    return {i for i, line in enumerate(text.splitlines(), 1) if MARK in line}


# ---------------------------------------------------------------- the cases


@dataclasses.dataclass
class Case:
    id: str
    text: str | None                 # netlist text; None: the netlist file does not exist
    fragments: tuple = ()            # regexes (case-insensitive), each must occur in the message
    status: int = 2
    lines: set | None = None         # acceptable LINEs; default: the lines marked #<-
    args: tuple = ()                 # extra command-line arguments
    files: dict = dataclasses.field(default_factory=dict)   # companion files next to the netlist
    location: bool = True            # the first line must be FILE:LINE:COL: error:
    max_seconds: float | None = None # wall time limit for the whole process

    def expected_lines(self) -> set | None:
        if self.lines is not None:
            return self.lines
        return marked_lines(self.text or "") or None


def bomb() -> str:
    """A 'billion laughs' document: 9 levels of 9 aliases, 9**9 scalars if expanded."""
    lines = ["netsim: 1", "name: lol", "domain: translational", "parameters:",
             "  a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]  " + MARK]
    names = "abcdefghi"
    for prev, cur in zip(names, names[1:]):
        lines.append(f"  {cur}: &{cur} [" + ", ".join([f"*{prev}"] * 9) + "]  " + MARK)
    return "\n".join(lines) + "\n" + net(head="", parameters="")


TABLE_CSV = "t [s],v [m/s]\n0,0\n0.02,0.05\n0.05,0.1\n"

INPUT_ERRORS = [
    # ---- element types, keys and parameters
    Case("unknown_type", net(elements=elements(
        "  B2: {type: dampr, nodes: [rail, body], b: b1}  " + MARK)),
        ("dampr", r"did you mean 'damper'")),
    Case("unknown_key", net(elements=elements(
        "  K2:",
        "    type: spring",
        "    nodes: [rail, body]",
        "    kk: 400 N/m  " + MARK)),
        (r"\bkk\b", r"did you mean 'k'")),
    Case("missing_parameter", net(elements=elements(
        "  K2: {type: spring, nodes: [rail, body]}  " + MARK)),
        (r"\bK2\b", r"\bk\b", r"missing|required|needs|no value|not given")),
    Case("wrong_dimension", net(elements=elements(
        "  K2:",
        "    type: spring",
        "    nodes: [rail, body]",
        "    k: 400 N*s/m  " + MARK)),
        (r"\bK2\b", r"\bk\b",
         r"N\s*/\s*m|newton\s*/\s*met",                                  # expected unit
         r"N\s*[*·]?\s*s\s*/\s*m|newton\s*\*\s*second\s*/\s*met")),      # given unit
    Case("negative_mass", net(elements=elements(
        "  M2:",
        "    type: mass",
        "    nodes: [body]",
        "    m: -0.5 kg  " + MARK)),
        (r"\bM2\b", r"positive|negative|> ?0|greater than|zero")),
    Case("zero_mass", net(elements=elements(
        "  M2:",
        "    type: mass",
        "    nodes: [body]",
        "    m: 0 kg  " + MARK)),
        (r"\bM2\b", r"positive|> ?0|greater than|zero|non-?zero")),
    Case("nan_value", net(elements=elements(
        "  K2:",
        "    type: spring",
        "    nodes: [rail, body]",
        "    k: .nan  " + MARK)),
        (r"nan|finite|not a number",)),
    Case("undefined_parameter", net(parameters=BASE["parameters"] + "  k2: 2*k9  " + MARK + "\n"),
         (r"\bk9\b",)),
    Case("expression_syntax", net(elements=elements(
        "  K2:",
        "    type: spring",
        "    nodes: [rail, body]",
        "    k: 2*(k1  " + MARK)),
        (r"parenthes|\)|syntax|unexpected|unclosed|unbalanced|unterminated",)),
    Case("duplicate_element", net(elements=elements(
        "  K1: {type: spring, nodes: [rail, body], k: 2*k1}  " + MARK)),
        ("duplicate", r"\bK1\b")),
    Case("duplicate_parameter", net(parameters=BASE["parameters"] + "  k1: 500 N/m  " + MARK + "\n"),
         ("duplicate", r"\bk1\b")),
    # ---- nodes and domains
    Case("spring_one_node", net(elements=elements(
        "  K2: {type: spring, nodes: [body], k: k1}  " + MARK)),
        (r"\bK2\b", r"\b2\b|two")),
    Case("spring_three_nodes", net(elements=elements(
        "  K2: {type: spring, nodes: [rail, body, ground], k: k1}  " + MARK)),
        (r"\bK2\b", r"\b2\b|two")),
    Case("mass_not_to_ground", net(elements=elements(
        "  M1: {type: mass, nodes: [body, rail], m: m1}  " + MARK, keep=("K1", "B1", "Y"))),
        (r"\bM1\b", "ground")),
    Case("two_domains_on_node", net(elements=elements(
        "  R1: {type: resistor, domain: electrical, nodes: [body, ground], R: 10 ohm}  " + MARK)),
        (r"\bbody\b", "domain")),
    # ---- top level
    Case("missing_version", net(head="name: errcase  " + MARK + "\ndomain: translational\n"),
         (r"netsim",)),
    Case("unknown_version", net(head="netsim: 7  " + MARK + "\nname: errcase\ndomain: translational\n"),
         (r"\b7\b",)),
    Case("unknown_top_key", net(elements="element:  " + MARK + "\n"
                                + "".join(BASE["elements"].splitlines(keepends=True)[1:])),
         (r"\belement\b", r"did you mean 'elements'")),
    Case("name_with_path", net(head="netsim: 1\nname: ../../evil  " + MARK + "\ndomain: translational\n"),
         ("evil", r"name|path")),
    Case("unknown_part", net(elements=elements(
        "  S1: {type: part, part: nosuchpart, ports: {top: body, bottom: rail},"
        " k: 1 N/m, b: 1 N*s/m}  " + MARK)),
        ("nosuchpart",)),
    # ---- waveforms
    Case("table_file_missing", net(elements=elements(
        "  Y:",
        "    type: velocity_source",
        "    nodes: [rail, ground]",
        "    waveform:",
        "      shape: table",
        "      file: nosuch.csv  " + MARK, keep=("M1", "K1", "B1"))),
        (r"nosuch\.csv",)),
    Case("table_no_such_column", net(elements=elements(
        "  Y:",
        "    type: velocity_source",
        "    nodes: [rail, ground]",
        "    waveform:",
        "      shape: table",
        "      file: drive.csv",
        "      time: t",
        "      value: speedz  " + MARK, keep=("M1", "K1", "B1"))),
        ("speedz",), files={"drive.csv": TABLE_CSV}),
    Case("unknown_shape", net(elements=elements(
        "  Y:",
        "    type: velocity_source",
        "    nodes: [rail, ground]",
        "    waveform:",
        "      shape: sinus  " + MARK,
        "      amplitude: 0.1 m/s",
        "      frequency: 1 Hz", keep=("M1", "K1", "B1"))),
        ("sinus", r"did you mean 'sine'")),
    Case("crank_rod_shorter", net(elements=elements(
        "  Y:",
        "    type: displacement_source",
        "    nodes: [rail, ground]",
        "    waveform:",
        "      shape: crank_slider  " + MARK,
        "      crank: 84 mm  " + MARK,
        "      rod: 25 mm  " + MARK,
        "      speed: 74 rpm", keep=("M1", "K1", "B1"))),
        (r"\brod\b", r"crank")),
    Case("frequency_length_unit", net(elements=elements(
        "  Y:",
        "    type: velocity_source",
        "    nodes: [rail, ground]",
        "    waveform:",
        "      shape: sine",
        "      amplitude: 0.1 m/s",
        "      frequency: 2 m  " + MARK, keep=("M1", "K1", "B1"))),
        ("frequency", r"\bm\b|met(er|re)|length")),
    # ---- probes
    Case("probe_unknown_node", net(probes="probes:\n  - v(body)\n  - v(nosuch)  " + MARK + "\n"),
         (r"\bnosuch\b",)),
    Case("probe_unknown_element", net(probes="probes:\n  - v(body)\n  - f(K9)  " + MARK + "\n"),
         (r"\bK9\b",)),
    Case("probe_split_by_flow_list", net(probes="probes: [v(rail,body)]  " + MARK + "\n"),
         (r"quot",)),
    # ---- analyses
    Case("stop_zero", net(analyses="analyses:\n  transient:\n    stop: 0 s  " + MARK
                          + "\n    step: 1 ms\n"),
         (r"\bstop\b",)),
    Case("stop_negative", net(analyses="analyses:\n  transient:\n    stop: -1 s  " + MARK
                              + "\n    step: 1 ms\n"),
         (r"\bstop\b",)),
    Case("start_after_stop", net(analyses="analyses:\n  transient:\n    start: 2 s  " + MARK
                                 + "\n    stop: 1 s  " + MARK + "\n    step: 1 ms\n"),
         (r"\bstart\b", r"\bstop\b")),
    Case("start_equals_stop", net(analyses="analyses:\n  transient:\n    start: 1 s  " + MARK
                                  + "\n    stop: 1 s  " + MARK + "\n    step: 1 ms\n"),
         (r"\bstart\b", r"\bstop\b")),
    Case("rtol_two", net(analyses="analyses:\n  transient:\n    stop: 0.05 s\n    step: 10 ms\n"
                         "    rtol: 2  " + MARK + "\n"),
         (r"\brtol\b",)),
    Case("initial_v_without_mass", net(analyses=(
        "analyses:\n  transient:\n    stop: 0.05 s\n    step: 10 ms\n    initial:\n"
        "      v(rail): 1 m/s  " + MARK + "\n")),
        (r"\brail\b",)),
    Case("initial_f_on_damper", net(analyses=(
        "analyses:\n  transient:\n    stop: 0.05 s\n    step: 10 ms\n    initial:\n"
        "      f(B1): 2 N  " + MARK + "\n")),
        (r"\bB1\b",)),
    # ---- the file itself
    Case("empty_file", "", ("empty",), lines={1}),
    Case("yaml_syntax", net(elements=(
        "elements:\n"
        "  M1: {type: mass, nodes: [body], m: m1}}  " + MARK + "\n"
        "  K1: {type: spring, nodes: [rail, body], k: k1}\n")),
        (r"yaml|syntax",)),
    Case("alias_bomb", bomb(), (r"alias|expand",), max_seconds=2.0),
    Case("nonexistent_file", None, (r"<PATH>|nosuch_netlist\.yaml",), location=False),
    # ---- command line
    Case("set_unknown_parameter", net(), (r"\bkx\b",), args=("--set", "kx=3 N/m"), location=False),
    Case("set_without_equals", net(), (r"=",), args=("--set", "k1"), location=False),
]


def spring(value: str, name: str = "K2") -> str:
    """An `elements:` block with one more spring whose `k:` line (marked) holds `value`."""
    return elements(f"  {name}:", "    type: spring", "    nodes: [rail, body]", f"    k: {value}  " + MARK)


def source(*waveform_lines: str, etype: str = "velocity_source") -> str:
    """An `elements:` block whose source Y has the given `waveform:` lines."""
    return elements("  Y:", f"    type: {etype}", "    nodes: [rail, ground]", *waveform_lines,
                    keep=("M1", "K1", "B1"))


def transient(*lines: str) -> str:
    """An `analyses:` block with a transient made of `lines`."""
    return "analyses:\n  transient:\n" + "".join(f"    {ln}\n" for ln in lines)


# More mistakes of issue 5's list, one per case (each differs from the base by one mistake).
INPUT_ERRORS += [
    # ---- element keys, parameters and values
    Case("extra_parameter", net(elements=elements(
        "  K2: {type: spring, nodes: [rail, body], k: k1, b: b1}  " + MARK)),
        (r"\bK2\b", r"'b'", r"no key|extra|not take")),
    Case("negative_damper", net(elements=elements(
        "  B2:", "    type: damper", "    nodes: [rail, body]", "    b: -3 N*s/m  " + MARK)),
        (r"\bB2\b", r"positive|negative")),
    Case("infinite_value", net(elements=spring(".inf")), (r"finite|infinite",)),
    Case("sqrt_of_negative", net(parameters=BASE["parameters"] + "  k2: sqrt(0 - 1)*1 N/m  " + MARK + "\n"),
         (r"\bk2\b", r"sqrt|negative|nan")),
    Case("parameter_of_wrong_dimension", net(elements=spring("m1")),
         (r"\bK2\b", r"N\s*/\s*m", r"\bkg\b")),
    Case("unknown_unit", net(elements=spring("400 blah")), (r"\bblah\b", r"unit")),
    Case("number_out_of_range", net(elements=spring("'1e999 N/m'")), (r"range|finite|large",)),
    Case("division_by_zero", net(parameters=BASE["parameters"] + "  k2: k1/0  " + MARK + "\n"),
         (r"division by zero|zero",)),
    Case("huge_exponent", net(parameters=BASE["parameters"] + "  k2: 10**10**10  " + MARK + "\n"),
         (r"exponent|large",)),
    Case("expression_too_deep", net(parameters=BASE["parameters"] + "  k2: " + "(" * 200 + "1"
                                    + ")" * 200 + "  " + MARK + "\n"), (r"deep|nest",)),
    Case("python_code_in_expression", net(parameters=BASE["parameters"]
                                          + "  k2: __import__('os').system('echo pwned')  " + MARK + "\n"),
         (r"\bk2\b", r"unexpected|character|syntax|undefined")),
    Case("duplicate_key_in_element", net(elements=elements(
        "  K2:", "    type: spring", "    nodes: [rail, body]", "    k: 1 N/m", "    k: 2 N/m  " + MARK)),
        ("duplicate", r"'k'")),
    Case("element_not_a_mapping", net(elements=elements("  K2: spring  " + MARK)),
         (r"\bK2\b", r"mapping")),
    Case("element_without_type", net(elements=elements("  K2: {nodes: [rail, body], k: k1}  " + MARK)),
         (r"\bK2\b", r"type")),
    Case("parameter_named_like_a_function", net(parameters=BASE["parameters"] + "  sqrt: 2  " + MARK + "\n"),
         (r"\bsqrt\b", r"function|constant")),
    Case("parameter_used_before_defined", net(parameters=(
        "parameters:\n  m1: 0.794 kg\n  k1: 2*k0  " + MARK + "\n  k0: 200 N/m\n  b1: 57.53 N*s/m\n")),
        (r"\bk0\b", r"above|undefined")),
    # ---- nodes and domains
    Case("element_without_nodes", net(elements=elements("  K2: {type: spring, k: k1}  " + MARK)),
         (r"\bK2\b", r"nodes")),
    Case("shorted_element", net(elements=elements("  K2: {type: spring, nodes: [body, body], k: k1}  " + MARK)),
         (r"\bK2\b", r"both nodes|shorted")),
    Case("node_is_a_boolean", net(elements=elements("  K2: {type: spring, nodes: [true, body], k: k1}  " + MARK)),
         (r"\bK2\b", r"not a name")),
    Case("electrical_element_in_mechanics", net(elements=elements(
        "  R1: {type: resistor, nodes: [body, ground], R: 10 ohm}  " + MARK)),
        (r"\bR1\b", r"electrical", r"translational")),
    Case("unknown_element_domain", net(elements=elements(
        "  K2: {type: spring, domain: mechanical, nodes: [rail, body], k: k1}  " + MARK)),
        (r"mechanical",)),
    # ---- parts
    Case("part_unknown_port", net(elements=elements(
        "  S1: {type: part, part: suspension, ports: {top: body, botom: rail}, k: 1 N/m, b: 1 N*s/m}  " + MARK)),
        (r"botom", r"did you mean 'bottom'")),
    Case("part_missing_parameter", net(elements=elements(
        "  S1: {type: part, part: suspension, ports: {top: body, bottom: rail}, k: 1 N/m}  " + MARK)),
        (r"\bS1\b", r"'b'")),
    Case("part_extra_parameter", net(elements=elements(
        "  S1: {type: part, part: suspension, ports: {top: body, bottom: rail}, k: 1 N/m,"
        " b: 1 N*s/m, m: 1 kg}  " + MARK)),
        (r"\bS1\b", r"'m'")),
    # ---- waveforms
    Case("source_in_wrong_unit", net(elements=source("    waveform: 3 N  " + MARK)),
         (r"\bY\b", r"m/s", r"\bN\b")),
    Case("waveform_without_shape", net(elements=source("    waveform: {amplitude: 1 m/s}  " + MARK)),
         (r"shape",)),
    Case("sine_without_amplitude", net(elements=source(
        "    waveform:  " + MARK, "      shape: sine  " + MARK, "      frequency: 1 Hz")),
        (r"amplitude",)),
    Case("sine_misspelt_key", net(elements=source(
        "    waveform:", "      shape: sine", "      amplitude: 1 m/s", "      frequency: 1 Hz",
        "      phaze: 0  " + MARK)),
        (r"phaze", r"did you mean 'phase'")),
    Case("pwl_back_in_time", net(elements=source(
        "    waveform:", "      shape: pwl", "      points: [[0, 0], [2 s, 1 m/s], [1 s, 0]]  " + MARK)),
        (r"back in time|decrease",)),
    Case("pulse_period_too_short", net(elements=source(
        "    waveform:  " + MARK, "      shape: pulse  " + MARK, "      high: 1 m/s", "      width: 2 s",
        "      period: 1 s")),
        (r"period",)),
    Case("derivative_three", net(elements=source(
        "    waveform:", "      shape: sine", "      amplitude: 1 m", "      frequency: 1 Hz",
        "      derivative: 3  " + MARK)),
        (r"derivative",)),
    Case("displacement_source_given_a_velocity", net(elements=source(
        "    waveform:  " + MARK, "      shape: sine  " + MARK, "      amplitude: 1 m/s", "      frequency: 1 Hz",
        etype="displacement_source")),
        (r"m/s", r"\bm\b")),
    Case("table_no_such_time_column", net(elements=source(
        "    waveform:", "      shape: table", "      file: drive.csv", "      time: tt  " + MARK,
        "      value: v")),
        (r"\btt\b",), files={"drive.csv": TABLE_CSV}),
    Case("table_file_is_a_directory", net(elements=source(
        "    waveform:", "      shape: table", "      file: .  " + MARK)),
        (r"director|cannot read",)),
    Case("table_file_empty", net(elements=source(
        "    waveform:", "      shape: table", "      file: empty.csv  " + MARK)),
        (r"empty",), files={"empty.csv": ""}),
    # ---- probes
    Case("probes_not_a_list", net(probes="probes: v(body)  " + MARK + "\n"), (r"list",)),
    Case("probe_unreadable", net(probes="probes:\n  - v(body)\n  - speed(body)  " + MARK + "\n"),
         (r"speed\(body\)",)),
    Case("probe_listed_twice", net(probes="probes:\n  - v(body)\n  - v(body)  " + MARK + "\n"),
         (r"twice",)),
    # ---- analyses
    Case("unknown_analysis", net(analyses="analyses:\n  transiet: {stop: 1 s}  " + MARK + "\n"),
         (r"transiet", r"did you mean 'transient'")),
    Case("misspelt_transient_field", net(analyses=transient("stop: 1 s", "stpe: 1 ms  " + MARK)),
         (r"stpe",)),
    Case("unknown_method", net(analyses=transient("stop: 1 s", "method: euler  " + MARK)),
         (r"euler",)),
    Case("step_zero", net(analyses=transient("stop: 1 s", "step: 0 s  " + MARK)), (r"\bstep\b",)),
    Case("too_many_points", net(analyses=transient("stop: 1e6 s", "step: 1 us  " + MARK)),
         (r"too many|points",)),
    Case("stop_in_metres", net(analyses=transient("stop: 1 m  " + MARK)), (r"\bstop\b", r"\bs\b")),
    Case("transient_without_stop", net(analyses="analyses:\n  transient:  " + MARK + "\n    step: 1 ms  "
                                       + MARK + "\n"), (r"\bstop\b",)),
    Case("initial_force_and_displacement", net(analyses=transient(
        "stop: 0.05 s", "initial:", "  x(body): 1 mm", "  f(K1): 2 N  " + MARK)),
        (r"f\(K1\)", r"x\(body\)")),
    Case("initial_on_unknown_node", net(analyses=transient(
        "stop: 0.05 s", "initial:", "  v(nobody): 1 m/s  " + MARK)), (r"nobody",)),
    Case("initial_in_wrong_unit", net(analyses=transient(
        "stop: 0.05 s", "initial:", "  v(body): 1 N  " + MARK)), (r"m/s", r"\bN\b")),
    # ---- the file itself
    Case("version_quoted", net(head='netsim: "1"  ' + MARK + "\nname: errcase\ndomain: translational\n"),
         (r"version",)),
    Case("tab_indentation", net(elements="elements:\n\tM1: {type: mass, nodes: [body], m: m1}  " + MARK + "\n"),
         (r"yaml|syntax",)),
    Case("broken_indentation", net(elements=(
        "elements:\n  M1: {type: mass, nodes: [body], m: m1}\n"
        "    K1: {type: spring, nodes: [rail, body], k: k1}  " + MARK + "\n")),
        (r"yaml|syntax",)),
    Case("not_a_mapping", "- netsim: 1  " + MARK + "\n- name: x\n", (r"mapping",)),
    Case("elements_empty", net(elements="elements:  " + MARK + "\n"), (r"elements",)),
    Case("absolute_name", net(head="netsim: 1\nname: /tmp/evil  " + MARK + "\ndomain: translational\n"),
         (r"name|path",)),
    Case("python_tag", net(elements=spring("!!python/object/apply:os.system ['touch pwned']")),
         (r"\bK2\b", r"list|value")),
    Case("undefined_alias", net(elements=spring("*stiff")), (r"alias|stiff",)),
]

# Mistakes the engine does not catch yet (they crash with an internal error, or pass silently,
# or point into the part file): issue 5 wants exit 2 at the netlist's line. Reported to the lead.
INPUT_ERRORS += [
    Case("domain_is_a_mapping", net(head="netsim: 1\nname: errcase\ndomain: {value: translational}  "
                                    + MARK + "\n"), (r"domain",)),
    Case("type_is_a_list", net(elements=elements("  K2: {type: [spring], nodes: [rail, body], k: k1}  "
                                                 + MARK)), (r"\bK2\b", r"type")),
    Case("element_domain_is_a_list", net(elements=elements(
        "  K2: {type: spring, domain: [translational], nodes: [rail, body], k: k1}  " + MARK)),
        (r"\bK2\b", r"domain")),
    Case("part_name_is_a_list", net(elements=elements(
        "  S1: {type: part, part: [suspension], ports: {top: body, bottom: rail}, k: 1 N/m,"
        " b: 1 N*s/m}  " + MARK)), (r"\bS1\b", r"part")),
    Case("shape_is_a_list", net(elements=source("    waveform: {shape: [sine], amplitude: 1 m/s,"
                                                " frequency: 1 Hz}  " + MARK)), (r"shape",)),
    Case("port_node_is_a_list", net(elements=elements(
        "  S1: {type: part, part: suspension, ports: {top: [body], bottom: rail}, k: 1 N/m,"
        " b: 1 N*s/m}  " + MARK)), (r"\bS1\b", r"not a name|node")),
    Case("port_node_is_a_boolean", net(elements=elements(
        "  S1: {type: part, part: suspension, ports: {top: body, bottom: false}, k: 1 N/m,"
        " b: 1 N*s/m}  " + MARK)), (r"\bS1\b", r"not a name|node|true/false")),
    Case("port_node_is_a_float", net(elements=elements(
        "  S1: {type: part, part: suspension, ports: {top: body, bottom: 0.5}, k: 1 N/m,"
        " b: 1 N*s/m}  " + MARK)), (r"\bS1\b", r"not a name|node")),
    Case("element_name_null", net(elements=elements("  null: {type: damper, nodes: [rail, body], b: b1}  "
                                                    + MARK)), (r"name",)),
    Case("part_parameter_of_wrong_dimension", net(elements=elements(
        "  S1:", "    type: part", "    part: suspension", "    ports: {top: body, bottom: rail}",
        "    k: 1 kg  " + MARK, "    b: 1 N*s/m")),
        (r"\bS1\b", r"N\s*/\s*m", r"\bkg\b")),
]

# The first hour of a student and the hardening of values and YAML (tests/read/test_values.py
# has the details): each an exit 2 at the offending line, never an internal error.
INPUT_ERRORS += [
    Case("unit_beyond_float_range", net(elements=spring("1 km^103")), (r"beyond the float range",)),
    Case("power_of_a_unit_beyond_float_range", net(elements=spring("(1 km)^999")),
         (r"beyond the float range",)),
    Case("subnormal_value", net(elements=spring("1e-310")), (r"smallest normal float",)),
    Case("integer_of_5000_digits", net(elements=spring("1" * 5000)), (r"out of range",)),
    Case("flow_list_500_deep", net(elements=spring("[" * 500 + "1" + "]" * 500)),
         (r"nesting depth",)),
    Case("tab_says_tab", net(elements=elements("\tK2: {type: spring, nodes: [rail, body], k: k1}  "
                                                  + MARK)), (r"a tab character", r"spaces")),
    Case("mass_with_ground_first", net(elements=elements(
        "  M2: {type: mass, nodes: [ground, body], m: m1}  " + MARK)), (r"write nodes: \[body\]",)),
    Case("unit_in_the_wrong_case", net(elements=spring("0.4 kn/m")),      # kn: pint's knot
         (r"expected a value in N/m", r"did you mean 'kN/m'")),
    Case("spice_suffix", net(elements=spring("1k")), (r"write 1000",)),
]

SINGULAR = [
    # a spring between two massless nodes, connected to nothing else: float1 and float2 float
    Case("floating_nodes", net(elements=elements(
        "  K9: {type: spring, nodes: [float1, float2], k: k1}  " + MARK)),
        (r"\bfloat1\b", r"\bfloat2\b"), status=3),
    # two velocity sources in parallel: a loop of across sources
    Case("parallel_velocity_sources", net(elements=elements(
        "  V1: {type: velocity_source, nodes: [rail, ground], waveform: 0.1 m/s}  " + MARK,
        "  V2: {type: velocity_source, nodes: [rail, ground], waveform: 0.2 m/s}  " + MARK,
        keep=("M1", "K1", "B1"))),
        (r"\bV1\b", r"\bV2\b"), status=3),
    # a force source alone into a node with nothing else: a cut-set of through sources
    Case("lonely_force_source", net(elements=elements(
        "  F1: {type: force_source, nodes: [lonely, ground], waveform: 1 N}  " + MARK)),
        (r"\bF1\b|\blonely\b",), status=3),
]

ALL = {c.id: c for c in INPUT_ERRORS + SINGULAR}
assert len(ALL) == len(INPUT_ERRORS) + len(SINGULAR), "case ids must be unique"


# ---------------------------------------------------------------- running


@dataclasses.dataclass
class Result:
    case: Case
    path: str
    out: Path
    root: Path
    status: int
    stdout: str
    stderr: str
    seconds: float


def run_netlist(path: str, out: Path, args=(), cwd: Path | None = None, timeout=120):
    cmd = [sys.executable, "-m", "netsim", "run", path, "--out", str(out), *args]
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=netsim_env(), timeout=timeout)
        status, stdout, stderr = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as exc:
        status = None
        stdout = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        stderr = (exc.stderr.decode() if isinstance(exc.stderr, bytes) else (exc.stderr or "")) \
            + f"\n[timed out after {timeout} s]"
    return status, stdout, stderr, time.monotonic() - t0


def _run_case(case: Case, base: Path) -> Result:
    root = base / case.id
    nets = root / "in" / "deeper"       # `name: ../../evil` from out/ would land in root
    nets.mkdir(parents=True)
    out = root / "out"
    for name, content in case.files.items():
        (nets / name).write_text(content)
    path = nets / ("nosuch_netlist.yaml" if case.text is None else f"{case.id}.yaml")
    if case.text is not None:
        path.write_text(case.text)
    status, stdout, stderr, seconds = run_netlist(str(path), out, case.args, cwd=nets,
                                                  timeout=30 if case.max_seconds else 120)
    return Result(case, str(path), out, root, status, stdout, stderr, seconds)


@pytest.fixture(scope="session")
def results(tmp_path_factory):
    base = tmp_path_factory.mktemp("errcases")
    cases = list(ALL.values())
    timed = [c for c in cases if c.max_seconds]
    rest = [c for c in cases if not c.max_seconds]
    workers = max(2, min(16, (os.cpu_count() or 2) * 2))
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        done = dict(zip((c.id for c in rest), pool.map(lambda c: _run_case(c, base), rest)))
    for c in timed:  # alone, so that the machine's load does not eat into the time limit
        done[c.id] = _run_case(c, base)
    return done


# ---------------------------------------------------------------- checking

_LOC = r"(?P<line>\d+):(?P<col>\d+)"


def first_record(stderr: str, path: str) -> tuple[str, str]:
    """(first stderr line, the first error's message with continuation lines, path masked)."""
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    if not lines:
        return "", ""
    rec = [lines[0]]
    for ln in lines[1:]:
        if re.match(r"^\S+:\d+:\d+: (error|warning): |^netsim: ", ln):
            break
        rec.append(ln)
    text = "\n".join(rec).replace(path, "<PATH>")
    text = re.sub(r"^<PATH>:\d+:\d+: error: ", "", text)
    return lines[0], text


def describe(r: Result) -> str:
    c = r.case
    return (f"\n--- netlist {r.path}:\n{c.text if c.text is not None else '(none)'}"
            f"--- args: {' '.join(c.args) or '(none)'}\n"
            f"--- exit status: {r.status} (expected {c.status}), {r.seconds:.2f} s\n"
            f"--- stderr:\n{r.stderr}--- stdout:\n{r.stdout}")


def check(r: Result):
    c = r.case
    info = describe(r)
    assert "Traceback" not in r.stderr and "Traceback" not in r.stdout, "a Python traceback" + info
    assert "internal error" not in r.stderr, "an internal error instead of a diagnosis" + info
    assert r.status == c.status, f"exit status {r.status}, expected {c.status}" + info

    first, message = first_record(r.stderr, r.path)
    if c.location:
        m = re.match(re.escape(r.path) + ":" + _LOC + r": error: ", first)
        assert m, f"first stderr line is not '{r.path}:LINE:COL: error: ...'" + info
        want = c.expected_lines()
        if want is not None:
            line = int(m.group("line"))
            assert line in want, f"error reported at line {line}, expected line {sorted(want)}" + info
        assert int(m.group("col")) >= 1, "columns are 1-based" + info
    else:
        m = re.match("(" + re.escape(r.path) + "(:" + _LOC + ")?|netsim): error: ", first)
        assert m, f"first stderr line is not 'FILE[:LINE:COL]: error: ...' or 'netsim: error: ...'" + info
    for frag in c.fragments:
        assert re.search(frag, message, re.IGNORECASE), \
            f"message lacks /{frag}/: {message!r}" + info

    written = [p for p in r.out.rglob("*") if p.is_file()] if r.out.exists() else []
    assert not written, f"files written by a failed run: {written}" + info
    strays = [p for p in r.root.rglob("*.csv") if p.parent != Path(r.path).parent]
    strays += list(r.root.parent.glob("evil*")) + list(r.root.glob("evil*"))
    assert not strays, f"files written outside --out: {strays}" + info
    if c.max_seconds:
        assert r.seconds < c.max_seconds, f"took {r.seconds:.2f} s, limit {c.max_seconds} s" + info


# ---------------------------------------------------------------- tests


def test_base_netlist_is_valid(tmp_path):
    """Every case is the base netlist with one mistake: the base itself must run (exit 0)."""
    path = tmp_path / "base.yaml"
    path.write_text(net())
    status, stdout, stderr, _ = run_netlist(str(path), tmp_path / "out")
    assert status == 0, f"base netlist fails: {status}\n{stderr}"
    assert (tmp_path / "out" / "errcase.csv").is_file()
    assert "Traceback" not in stderr


@pytest.mark.parametrize("case_id", [c.id for c in INPUT_ERRORS])
def test_input_error(results, case_id):
    check(results[case_id])


@pytest.mark.parametrize("case_id", [c.id for c in SINGULAR])
def test_singular_network(results, case_id):
    check(results[case_id])


def test_every_case_is_marked():
    """Cases that check a location must say which line(s) they expect."""
    for c in ALL.values():
        if c.location and c.status == 2:
            assert c.expected_lines(), f"case {c.id} has no {MARK} marker"


def test_oversized_file_is_rejected_quickly(tmp_path):
    """A file beyond netsim.read.yamlpos.MAX_BYTES is refused before it is read (a sparse file here)."""
    from netsim.read.yamlpos import MAX_BYTES

    path = tmp_path / "huge.yaml"
    with open(path, "wb") as fh:
        fh.write(b"netsim: 1\n")
        fh.truncate(MAX_BYTES + 1)
    status, stdout, stderr, seconds = run_netlist(str(path), tmp_path / "out", timeout=60)
    assert status == 2, stderr
    assert re.match(re.escape(str(path)) + r":1:1: error: .*larger than", stderr), stderr
    assert "Traceback" not in stderr and seconds < 5.0
    assert not (tmp_path / "out").exists()


def test_yaml_tags_run_no_code(tmp_path):
    """`!!python/...` tags are plain data to netsim: nothing is executed, the value is refused."""
    path = tmp_path / "tag.yaml"
    path.write_text(net(elements=elements(
        "  K2: {type: spring, nodes: [rail, body], k: !!python/object/apply:os.system ['touch pwned']}")))
    status, _, stderr, _ = run_netlist(str(path), tmp_path / "out", cwd=tmp_path)
    assert status == 2 and "Traceback" not in stderr
    assert not (tmp_path / "pwned").exists()


def test_at_least_thirty_distinct_mistakes():
    """Issue 5: a corpus of at least 30 malformed netlists, one per mistake."""
    assert len(INPUT_ERRORS) >= 30 and len({c.text for c in INPUT_ERRORS}) >= 30
