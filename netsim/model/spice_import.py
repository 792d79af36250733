"""A SPICE deck as netsim netlist YAML (`netsim import deck.cir`): the linear subset.

Cards read (SPICE letter case ignored, names kept as written):

- R, L, C (`name n+ n- value`), V and I (`DC v`, a bare value, `PULSE(...)` with SPICE's
  defaults TD 0, TR and TF the `.tran` step, PW and PER the `.tran` stop (within the run one
  pulse that never ends: netsim's default infinite width and period), `SIN(VO VA FREQ
  TD)`, `PWL(t1 v1 ...)`, `AC mag` noted as the ac analysis's input), E and G (`n+ n- nc+ nc-
  gain`: vcvs, vccs), F and H (`n+ n- Vsense gain`: cccs, ccvs), K (`L1 L2 k`), X (a
  `.subckt` flattened: inner elements `R.X1.R1`, as ngspice names them, inner nodes `X1.n`);
- `.tran TSTEP TSTOP [TSTART [TMAX]] [uic]` -> transient (step TSTEP), `.ac dec N F1 F2`
  -> ac, `.param name=value` -> parameters, `.end`, and `.control ... .endc`, `.options`,
  `.save`, `.print`, `.plot`, `.probe`, `.op` skipped (output and solver settings);
- values: SPICE numbers (`1k`, `10p`, `1meg`, `10uF`) or `{expression}` of parameters;
- node 0 is ground.

Anything else (a semiconductor, `.model`, `.include`, `.lib`, an element option such as
`IC=`) is an input error at `deck.cir:LINE:COL` saying what is not supported. This floor
reads the deck text only (`netsim.read.spice_text`); the YAML it writes is then loaded and
checked as any netlist is.
"""
from __future__ import annotations

import json
import re

from ..errors import InputError, Pos
from ..read.spice_text import Token, cards, is_number, number, split_number

TYPES = {"r": ("resistor", "R"), "l": ("inductor", "L"), "c": ("capacitor", "C")}
CONTROLLED = {"e": "vcvs", "g": "vccs", "f": "cccs", "h": "ccvs"}
SKIPPED = {".options", ".option", ".save", ".print", ".plot", ".probe", ".op", ".width",
           ".title"}
SEMICONDUCTORS = {"d": "a diode", "q": "a bipolar transistor", "m": "a MOSFET",
                  "j": "a JFET", "z": "a MESFET", "b": "a behavioural source",
                  "s": "a switch", "w": "a switch", "t": "a transmission line",
                  "u": "a distributed element", "o": "a lossy line", "y": "a lossy line",
                  "a": "an XSPICE code model", "n": "a device model", "p": "a coupled line"}
_EXPR_TOKEN = re.compile(r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?[A-Za-zµμ]*|[A-Za-z_]\w*|\S")


def _q(text) -> str:
    """A YAML scalar: a JSON string (valid YAML) unless it is a plain float."""
    return repr(text) if isinstance(text, float) else json.dumps(text, ensure_ascii=False)


class _Reader:
    """The deck being read: parameters, elements, analyses, in deck order."""

    def __init__(self, file: str):
        self.file = file
        self.params, self.elements, self.notes = [], [], []
        self.tran = self.ac = None
        self.ac_input = None
        self.subckts = {}
        self.pending = []        # sources whose PULSE waits for .tran's defaults
        self.spelling = {}       # lower-case node or element name -> its first spelling

    def spelled(self, text: str, kind: str) -> str:
        """`text` as first written in the deck (SPICE ignores letter case: `mid` is `MID`)."""
        return self.spelling.setdefault((kind, text.lower()), text)

    def pos(self, tok: Token) -> Pos:
        return Pos(self.file, tok.line, tok.col)

    def fail(self, tok: Token, message: str, hint: str | None = None):
        raise InputError(message, self.pos(tok), hint)

    # values -----------------------------------------------------------------------------
    def expression(self, tok: Token) -> str:
        """A `{...}` expression in netsim's syntax: names folded to lower case, SPICE
        numbers to plain ones, `^` to `**`."""
        body = tok.text[1:-1] if tok.text.endswith("}") else self.fail(tok, "unclosed '{'")
        out = []
        for m in _EXPR_TOKEN.finditer(body):
            t = m.group(0)
            if t[0].isdigit() or t[0] == ".":
                got = split_number(t)
                if got is None or not re.fullmatch(r"[A-Za-z]*", got[1]):
                    self.fail(tok, f"not a number in the expression: {t!r}")
                out.append(repr(got[0]))
            elif t[0].isalpha() or t[0] == "_":
                out.append(t.lower())
            else:
                out.append("**" if t == "^" else t)
        return " ".join(out)

    def value(self, tok: Token, what: str = "a value"):
        """A float, or an expression string for a `{...}` token or a parameter's name."""
        if tok.text.startswith("{"):
            return self.expression(tok)
        if is_number(tok.text):
            return number(tok, self.file, what)
        if tok.low in {p[0] for p in self.params}:
            return tok.low
        self.fail(tok, f"expected {what} (a number such as 1k, 10p, 2.2u, or {{expression}}),"
                  f" got {tok.text!r}")

    # cards ------------------------------------------------------------------------------
    def element(self, name: str, fields: str, card_line: int):
        self.elements.append((name, fields, card_line))


def _group(r: _Reader, toks: list, k: int, head: Token):
    """The values inside `( ... )` starting at toks[k] == '(' (or bare ones to the end)."""
    if k < len(toks) and toks[k].text == "(":
        end = next((j for j in range(k + 1, len(toks)) if toks[j].text == ")"), None)
        if end is None:
            r.fail(head, f"{head.text}( has no closing ')'")
        return toks[k + 1:end], end + 1
    return toks[k:], len(toks)


def _source(r: _Reader, name: str, toks: list, nodes: str, kind: str, line: int):
    """V or I: its DC value or waveform, and AC noted as the ac input."""
    k, wave = 3, None
    while k < len(toks):
        t = toks[k]
        if t.low == "dc":
            wave = r.value(toks[k + 1]) if k + 1 < len(toks) else r.fail(t, "DC needs a value")
            k += 2
        elif t.low == "ac":
            args, k = toks[k + 1:k + 3], k + 1
            if args and (is_number(args[0].text) or args[0].text.startswith("{")):
                k += 1
                mag = r.value(args[0])
                if mag != 1.0:
                    r.notes.append(f"deck line {t.line}: {name} AC {args[0].text}: netsim's ac"
                                   " analysis gives the response to a unit input (SPICE's"
                                   f" is {args[0].text} times it)")
                if len(args) > 1 and is_number(args[1].text):
                    if number(args[1], r.file) != 0:
                        r.fail(args[1], "an AC phase other than 0 is not supported")
                    k += 1
            r.ac_input = name
        elif t.low in ("pulse", "sin", "pwl"):
            args, k = _group(r, toks, k + 1, t)
            wave = (t.low, t, [r.value(a) for a in args])
        elif t.low in ("exp", "sffm", "am", "trnoise", "trrandom", "distof1", "distof2"):
            r.fail(t, f"the {t.text.upper()} waveform is not supported",
                   "netsim import reads DC, PULSE, SIN, PWL and AC")
        elif wave is None and (is_number(t.text) or t.text.startswith("{")):
            wave = r.value(t)
            k += 1
        else:
            r.fail(t, f"{t.text!r} is not supported on a source")
    r.pending.append((name, kind, nodes, wave, line, len(r.elements)))
    r.element(name, None, line)


def _waveform(r: _Reader, wave) -> str:
    """The YAML waveform of a source (after `.tran` is known, for PULSE's defaults)."""
    if wave is None:
        return "0.0"
    if not isinstance(wave, tuple):
        return _q(wave)
    shape, tok, a = wave
    step, stop = (r.tran or (None, None))[:2]
    if shape == "pulse":
        if len(a) < 2:
            r.fail(tok, "PULSE needs at least V1 and V2")
        if len(a) > 7:
            r.fail(tok, "PULSE takes at most 7 values (V1 V2 TD TR TF PW PER)")
        keys = ("low", "high", "delay", "rise", "fall", "width", "period")
        # SPICE's defaults: TD 0, TR and TF the .tran step; PW and PER the .tran stop, which
        # within the run is one pulse never ending: netsim's infinite width and period.
        dflt = [None, None, 0.0, step, step, "inf", "inf"]
        vals = a + dflt[len(a):]
        if any(v is None for v in vals):
            r.fail(tok, "PULSE without TR or TF needs a .tran (SPICE's default is its step)")
        return "{shape: pulse, " + ", ".join(f"{k}: {_q(v)}" for k, v in zip(keys, vals)
                                             if v != "inf") + "}"
    if shape == "sin":
        if not 3 <= len(a) <= 6:
            r.fail(tok, "SIN takes VO VA FREQ [TD [THETA [PHASE]]]")
        if len(a) > 4 and a[4] != 0.0:
            r.fail(tok, "SIN with a damping THETA other than 0 is not supported")
        if len(a) > 5 and a[5] != 0.0:
            r.fail(tok, "SIN with a PHASE other than 0 is not supported")
        keys = ("offset", "amplitude", "frequency", "delay")
        return "{shape: sine, " + ", ".join(f"{k}: {_q(v)}" for k, v in zip(keys, a)) + "}"
    if len(a) < 2 or len(a) % 2:
        r.fail(tok, "PWL needs pairs of time and value")
    pts = ", ".join(f"[{_q(a[i])}, {_q(a[i + 1])}]" for i in range(0, len(a), 2))
    return "{shape: pwl, points: [" + pts + "]}"


def _card(r: _Reader, toks: list, line: int, prefix: str = "", nodemap=None):
    """One element card (inside a subcircuit instance `prefix` with its node map)."""
    nodemap = nodemap or {}
    head = toks[0]
    letter = head.low[0]
    def ref(n: str) -> str:
        n = r.spelled(f"{prefix}.{n}" if prefix else n, "element")
        if not prefix:
            return n
        inner = n[len(prefix) + 1:]
        return f"{inner[0]}.{prefix}.{inner}"

    name = ref(head.text)

    def node(t: Token) -> str:
        if t.low in nodemap:
            return nodemap[t.low]
        if t.text == "0" or t.low == "gnd":
            return "ground"
        return r.spelled(f"{prefix}.{t.text}" if prefix else t.text, "node")

    def need(n: int, form: str):
        if len(toks) < n:
            r.fail(head, f"{head.text}: expected {form}")

    if letter in TYPES:
        need(4, "NAME N+ N- VALUE")
        if len(toks) > 4:
            r.fail(toks[4], f"{toks[4].text!r} on {head.text} is not supported"
                   " (an element option: netsim starts at rest; a model name)")
        typ, key = TYPES[letter]
        r.element(name, f"type: {typ}, nodes: [{_q(node(toks[1]))}, {_q(node(toks[2]))}],"
                  f" {key}: {_q(r.value(toks[3]))}", line)
    elif letter in ("v", "i"):
        need(3, "NAME N+ N- [DC] VALUE | waveform")
        nodes = f"[{_q(node(toks[1]))}, {_q(node(toks[2]))}]"
        _source(r, name, toks, nodes, "voltage_source" if letter == "v" else "current_source",
                line)
    elif letter in ("e", "g"):
        need(6, "NAME N+ N- NC+ NC- GAIN")
        if len(toks) > 6:
            r.fail(toks[3], f"{head.text}: a polynomial or behavioural form is not supported")
        ctrl = f"v({node(toks[3])}, {node(toks[4])})"
        r.element(name, f"type: {CONTROLLED[letter]}, nodes: [{_q(node(toks[1]))},"
                  f" {_q(node(toks[2]))}], control: {_q(ctrl)}, gain: {_q(r.value(toks[5]))}",
                  line)
    elif letter in ("f", "h"):
        need(5, "NAME N+ N- VSENSE GAIN")
        if len(toks) > 5:
            r.fail(toks[5], f"{head.text}: a polynomial form is not supported")
        r.element(name, f"type: {CONTROLLED[letter]}, nodes: [{_q(node(toks[1]))},"
                  f" {_q(node(toks[2]))}], control: {_q(f'i({ref(toks[3].text)})')},"
                  f" gain: {_q(r.value(toks[4]))}", line)
    elif letter == "k":
        need(4, "NAME L1 L2 K")
        r.element(name, f"type: mutual_inductance, inductors: [{_q(ref(toks[1].text))},"
                  f" {_q(ref(toks[2].text))}], k: {_q(r.value(toks[3]))}", line)
    elif letter == "x":
        sub = r.subckts.get(toks[-1].low)
        if sub is None:
            r.fail(toks[-1], f"no .subckt named {toks[-1].text!r} in the deck")
        ports, body = sub
        if len(toks) - 2 != len(ports):
            r.fail(head, f"{head.text}: {len(toks) - 2} nodes for subcircuit"
                   f" {toks[-1].text} of {len(ports)} ports")
        inner = f"{prefix}.{head.text}" if prefix else head.text
        nmap = {p: node(t) for p, t in zip(ports, toks[1:-1])}
        for card in body:
            _card(r, card.tokens, card.line, inner, nmap)
            name_, fields, line_ = r.elements[-1]
            r.elements[-1] = (name_, fields, f"{line_} ({inner}, line {head.line})")
    elif letter in SEMICONDUCTORS:
        r.fail(head, f"{head.text} is {SEMICONDUCTORS[letter]}: not supported",
               "netsim import reads the linear elements R L C V I E F G H K and X")
    else:
        r.fail(head, f"{head.text!r} is not a SPICE element netsim can read")


def _dot(r: _Reader, toks: list):
    """A dot card at the top level."""
    head = toks[0]
    if head.low == ".tran":
        vals = [t for t in toks[1:] if t.low != "uic"]
        if len(vals) == len(toks) - 1:
            r.notes.append(f"deck line {head.line}: .tran without UIC: SPICE starts from its"
                           " operating point, netsim from rest (every state 0)")
        if len(vals) < 2:
            r.fail(head, ".tran needs TSTEP and TSTOP")
        step, stop = (number(t, r.file, "a time") for t in vals[:2])
        start = number(vals[2], r.file, "a time") if len(vals) > 2 else 0.0
        r.tran = (step, stop, start)
    elif head.low == ".ac":
        if len(toks) != 5:
            r.fail(head, ".ac needs dec N F1 F2")
        if toks[1].low != "dec":
            r.fail(toks[1], f".ac {toks[1].text} is not supported (only dec)")
        r.ac = tuple(number(t, r.file) for t in toks[2:5])
    elif head.low == ".param":
        k = 1
        while k < len(toks):
            if k + 2 >= len(toks) or toks[k + 1].text != "=":
                r.fail(toks[k], ".param needs NAME = VALUE")
            r.params.append((toks[k].low, r.value(toks[k + 2]), toks[k].line))
            k += 3
    elif head.low in SKIPPED:
        r.notes.append(f"deck line {head.line}: {head.text} skipped")
    elif head.low in (".model", ".include", ".inc", ".lib"):
        r.fail(head, f"{head.text} is not supported (device models: netsim import reads only"
               " linear circuits)")
    else:
        r.fail(head, f"{head.text} is not supported")


def read(text: str, file: str = "<deck>") -> _Reader:
    """The records of deck `text`: subcircuits collected, cards read, control blocks skipped."""
    r = _Reader(file)
    title, all_cards = cards(text)
    r.title = title
    top, stack = [], None
    skipping = False
    for card in all_cards:
        low = card.tokens[0].low
        if skipping:
            skipping = low != ".endc"
            continue
        if low == ".control":
            skipping = True
        elif low == ".subckt":
            if stack is not None:
                r.fail(card.tokens[0], "a .subckt inside a .subckt is not supported")
            if len(card.tokens) < 2:
                r.fail(card.tokens[0], ".subckt needs a name")
            if any(t.low.startswith("params") or t.text == "=" for t in card.tokens):
                r.fail(card.tokens[0], ".subckt with params: is not supported")
            stack = (card.tokens[1].low, [t.low for t in card.tokens[2:]], [])
        elif low == ".ends":
            if stack is None:
                r.fail(card.tokens[0], ".ends without .subckt")
            r.subckts[stack[0]] = (stack[1], stack[2])
            stack = None
        elif stack is not None:
            if low.startswith("."):
                r.fail(card.tokens[0], f"{card.tokens[0].text} inside a .subckt is not supported")
            stack[2].append(card)
        elif low == ".end":
            break
        else:
            top.append(card)
    for card in top:
        if card.tokens[0].low.startswith("."):
            _dot(r, card.tokens)
    for card in top:
        if not card.tokens[0].low.startswith("."):
            _card(r, card.tokens, card.line)
    return r


def to_yaml(text: str, file: str = "<deck>", name: str = "deck") -> str:
    """The netsim netlist YAML of SPICE deck `text` (see the module's docstring).

    Raises
    ------
    InputError
        At `file:LINE:COL`: a card or value netsim import does not read.
    """
    r = read(text, file)
    if not r.elements:
        raise InputError("the deck has no elements", Pos(file))
    els = list(r.elements)
    for src, kind, nodes, wave, line, k in r.pending:
        els[k] = (src, f"type: {kind}, nodes: {nodes}, waveform: {_waveform(r, wave)}",
                  els[k][2])
    out = [f"# imported by netsim import from {file}", "netsim: 1", f"name: {_q(name)}",
           f"title: {_q(r.title or name)}", "domain: electrical"]
    if r.params:
        out.append("parameters:")
        out += [f"  {p}: {_q(v)}    # deck line {line}" for p, v, line in r.params]
    out.append("elements:")
    out += [f"  {_q(n)}: {{{f}}}    # deck line {line}" for n, f, line in els]
    if r.tran or r.ac:
        out.append("analyses:")
    if r.tran:
        step, stop, start = r.tran
        out.append(f"  transient: {{stop: {stop!r}, step: {step!r}"
                   + (f", start: {start!r}" if start else "") + "}")
    if r.ac:
        n, f1, f2 = r.ac
        if r.ac_input is None:
            raise InputError(".ac without a source with AC", Pos(file))
        out.append(f"  ac: {{start: {f1!r}, stop: {f2!r}, points: {int(n)},"
                   f" input: {_q(r.ac_input)}}}")
    out += [f"# {n}" for n in r.notes]
    return "\n".join(out) + "\n"
