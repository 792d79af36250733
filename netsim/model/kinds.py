"""The element kinds, written once: what each kind stamps, stores, offers as probes and maps to.

The engine knows kinds, never element types: which type of which domain has which kind is
data in `components/` (see `netsim.model.library`). Each kind here says, for one element of
that kind with ports ``(p0, n0), (p1, n1), ...``:

- its **through** variable per port, as a linear form over the unknowns x, their rates ẋ
  and the element's drive u (so the probes f(E), a(E), x(E) and the KCL rows follow);
- its **own unknowns** (``j0``: a through variable the network must solve for) and the
  **rows** its law adds for them (MNA's extra rows);
- what it **stores** (across store, through store, nothing), its **symbolic law** (an
  admittance ``s**a · p**b``), its **analog** under each analogy, and the **title** `check`
  shows.

The stamp of an element is then its KCL entries (each port's through leaves p and enters n)
plus its rows: `Kind.stamp`. A new kind (an ideal transformer: one unknown ``j0``, port b's
through ``-p·j0``, one row ``v(p0) - v(n0) - p·(v(p1) - v(n1)) = 0``) is one more entry of
`KINDS`, with no change to the assembler.

Coefficients are written ``"1"``, ``"-1"``, ``"p"``, ``"-p"``, ``"1/p"``, ``"-1/p"``: the sign
and the power of the element's coefficient p (`Element.p`).
"""
from __future__ import annotations

from dataclasses import dataclass

# The kind constants: every module names kinds through these, never as bare strings.
A = "A"                                 # across store: through = p·d(across)/dt
T = "T"                                 # through store: d(through)/dt = across / p
D = "D"                                 # dissipator: through = across / p
ACROSS_SOURCE = "across_source"         # imposes across(p) - across(n) = u(t)
THROUGH_SOURCE = "through_source"       # drives its through variable u(t) from p to n
TRANSFORMER = "transformer"             # two ports: across(a) = p·across(b), through(b) = -p·through(a)
GYRATOR = "gyrator"                     # two ports: through(a) = p·across(b), through(b) = -p·across(a)
CONTROLLED_ACROSS = "controlled_across_source"    # across(p) - across(n) = p·control(t)
CONTROLLED_THROUGH = "controlled_through_source"  # through = p·control(t), from p to n
MUTUAL = "mutual"                       # no port: couples two T-kind elements' rows by M = p
LAW_T = "law_T"                         # a T-kind type with a law (B1): through = g(∫across), its
LAW_D = "law_D"                         # ... a D-kind one: through = h(across)
LAW_A = "law_A"                         # ... an A-kind one: ∫through = c(across) (a charge law)
STOP = "stop"                           # switched (extension B2): free / contact beyond lower, upper
FRICTION = "friction"                   # switched: stuck (across 0) / sliding (Coulomb + viscous)
DIODE = "diode"                         # switched: on / off, a piecewise-linear resistor
SWITCH = "switch"                       # switched by time: closed / open

# What a kind stores (its state): the across difference, the through variable, or nothing.
ACROSS_STORE = "across"
THROUGH_STORE = "through"

# The spaces a linear form reads: the unknowns x, their rates ẋ, the drives u, and the
# control of a controlled source (its probe's own linear form over x, ẋ and u, laid in when
# the element is stamped: `netsim.engine.assemble`).
X, DX, U, C = "x", "dx", "u", "c"


@dataclass(frozen=True)
class Term:
    """One term of a linear form: `coef` times `local` of `space` (x, dx or u).

    `local` names an end of a port (``p0``, ``n0``, ``p1``, ...), an own unknown of the
    element (``j0``, ...) or its drive (``u``)."""

    space: str
    local: str
    coef: str


@dataclass(frozen=True)
class Entry:
    """One stamp entry: `coef` at (`row`, `col`) of matrix `matrix` (E, G or B of
    E·ẋ + G·x = B·u); rows and columns are local names as in `Term`."""

    matrix: str
    row: str
    col: str
    coef: str


@dataclass(frozen=True)
class Kind:
    """One element kind: its stamp, its state, its probes, its symbolic law and its analogs."""

    name: str
    title: str                  # the heading `netsim check` lists the elements under
    law: str                    # the law in words (for readers and docs)
    through: tuple              # per port: a tuple of Terms, the port's through variable
    unknowns: tuple = ()        # its own unknowns (local names), in the order they are numbered
    rows: tuple = ()            # Entries of the rows of its own unknowns (its law)
    drive: bool = False         # a source: one column of B, its waveform
    state: str | None = None    # ACROSS_STORE, THROUGH_STORE or None
    admittance: tuple | None = None   # (power of s, power of p): through = s^a·p^b·across
    analog: tuple = ()          # (analogy, kind) pairs: the kind of its analog
    coupler: bool = False       # an ideal two-port joining two domains (transformer, gyrator)
    controlled: bool = False    # a source whose value is p × a probe of the network
    couples: int = 0            # a port-less kind that couples this many T-kind elements
    law_of: str = ""            # a law in place of p (extension B1) is of this variable: "x" the
                                # integral of the across difference, "v" the across difference
    law_row: str = ""           # a law kind: the own unknown whose row gets −g(argument)
    law_arg: tuple = ()         # ... and the argument of g, a linear form (Terms over x)
    modes: tuple = ()           # a switched kind's modes (extension B2): its row in each mode
                                # is written by netsim.engine.switched, from the element's values
    law_gives: str = ""         # ... and gives "through" (spring, damper) or "integral", the
                                # integral of the through variable (a capacitor's charge)

    @property
    def ports(self) -> int:
        """How many ports an element of this kind has."""
        return len(self.through)

    @property
    def passive(self) -> bool:
        """True for the kinds with a parameter and an admittance (A, T, D)."""
        return self.admittance is not None

    @property
    def stamp(self) -> tuple:
        """Every entry one element adds: each port's through leaves p, enters n (KCL rows:
        x terms into G, ẋ terms into E, u terms into B with the sign turned, as B·u is on
        the right-hand side), then the rows of its own unknowns."""
        out = []
        for k, terms in enumerate(self.through):
            for node, sign in ((f"p{k}", 1), (f"n{k}", -1)):
                for t in terms:
                    matrix = {X: "G", DX: "E", U: "B", C: "C"}[t.space]
                    turn = -sign if t.space == U else sign
                    out.append(Entry(matrix, node, t.local, _signed(t.coef, turn)))
        return tuple(out) + tuple(self.rows)

    @property
    def probes(self) -> tuple:
        """The probe letters an element of this kind answers: f (its through), x (its
        integral), and a (its rate) unless the rate needs ẍ (an A kind's through is p·ẋ)."""
        if not self.through:
            return ()
        rate = all(t.space not in (DX, C) for terms in self.through for t in terms)
        return ("f", "x", "a") if rate else ("f", "x")

    def analog_of(self, analogy: str) -> str:
        """The kind of this kind's analog under `analogy` (mobility, impedance)."""
        return dict(self.analog)[analogy]


def _signed(coef: str, sign: int) -> str:
    """`coef` with its sign multiplied by `sign` (+1 or -1)."""
    if sign > 0:
        return coef
    return coef[1:] if coef.startswith("-") else "-" + coef


def sign_power(coef: str) -> tuple:
    """The sign (+1, -1) and the power of p (1, 0, -1) a coefficient text stands for."""
    return _COEF[coef]


def coefficient(coef: str, p):
    """The value of a coefficient text for the element coefficient `p` (a number or an array).

    Parameters
    ----------
    coef : str
        ``"1"``, ``"-1"``, ``"p"``, ``"-p"``, ``"1/p"`` or ``"-1/p"``.
    p : float or numpy.ndarray
        The element coefficient (`Element.p`).
    """
    sign, power = _COEF[coef]
    if power == 0:
        return float(sign)          # (a source has no p: its ones must not read it)
    return sign * p if power == 1 else sign / p


_COEF = {"1": (1, 0), "-1": (-1, 0), "p": (1, 1), "-p": (-1, 1), "1/p": (1, -1), "-1/p": (-1, -1)}


def _across(coef: str, port: int = 0) -> tuple:
    """The across of port `port` (x at p minus x at n) times `coef`."""
    return (Term(X, f"p{port}", coef), Term(X, f"n{port}", _signed(coef, -1)))


def _rate_of_across(coef: str, port: int = 0) -> tuple:
    """The rate of the across of port `port` times `coef`."""
    return (Term(DX, f"p{port}", coef), Term(DX, f"n{port}", _signed(coef, -1)))


_MOBILITY_IMPEDANCE = ("mobility", "impedance")

KINDS = {
    A: Kind(A, "A, across stores", "through = p·d(across)/dt",
            through=(_rate_of_across("p"),), state=ACROSS_STORE, admittance=(1, 1),
            law_of="v", law_gives="integral",
            analog=tuple(zip(_MOBILITY_IMPEDANCE, (A, T)))),
    T: Kind(T, "T, through stores", "d(through)/dt = across / p",
            through=((Term(X, "j0", "1"),),), unknowns=("j0",),
            rows=(Entry("E", "j0", "j0", "p"), Entry("G", "j0", "p0", "-1"),
                  Entry("G", "j0", "n0", "1")),
            state=THROUGH_STORE, admittance=(-1, -1), law_of="x", law_gives="through",
            analog=tuple(zip(_MOBILITY_IMPEDANCE, (T, A)))),
    D: Kind(D, "D, dissipators", "through = across / p",
            through=(_across("1/p"),), admittance=(0, -1), law_of="v", law_gives="through",
            analog=tuple(zip(_MOBILITY_IMPEDANCE, (D, D)))),
    ACROSS_SOURCE: Kind(ACROSS_SOURCE, "across sources", "across(p) - across(n) = u(t)",
                        through=((Term(X, "j0", "1"),),), unknowns=("j0",),
                        rows=(Entry("G", "j0", "p0", "1"), Entry("G", "j0", "n0", "-1"),
                              Entry("B", "j0", "u", "1")),
                        drive=True,
                        analog=tuple(zip(_MOBILITY_IMPEDANCE, (ACROSS_SOURCE, THROUGH_SOURCE)))),
    THROUGH_SOURCE: Kind(THROUGH_SOURCE, "through sources", "through = u(t), from p to n",
                         through=((Term(U, "u", "1"),),), drive=True,
                         analog=tuple(zip(_MOBILITY_IMPEDANCE, (THROUGH_SOURCE, ACROSS_SOURCE)))),
}

# the couplers: port a is (p0, n0), port b (p1, n1); neither stores anything
KINDS[TRANSFORMER] = Kind(
    TRANSFORMER, "couplers", "across(a) = p·across(b), through(b) = -p·through(a)",
    through=((Term(X, "j0", "1"),), (Term(X, "j0", "-p"),)), unknowns=("j0",),
    rows=(Entry("G", "j0", "p0", "1"), Entry("G", "j0", "n0", "-1"),
          Entry("G", "j0", "p1", "-p"), Entry("G", "j0", "n1", "p")),
    analog=tuple(zip(_MOBILITY_IMPEDANCE, (TRANSFORMER, TRANSFORMER))), coupler=True)
KINDS[GYRATOR] = Kind(
    GYRATOR, "couplers", "through(a) = p·across(b), through(b) = -p·across(a)",
    through=(_across("p", 1), _across("-p", 0)),
    analog=tuple(zip(_MOBILITY_IMPEDANCE, (GYRATOR, GYRATOR))), coupler=True)
# controlled sources: `control` (a probe's linear form, space C) in place of the drive u
KINDS[CONTROLLED_ACROSS] = Kind(
    CONTROLLED_ACROSS, "controlled sources", "across(p) - across(n) = p·control(t)",
    through=((Term(X, "j0", "1"),),), unknowns=("j0",),
    rows=(Entry("G", "j0", "p0", "1"), Entry("G", "j0", "n0", "-1"),
          Entry("C", "j0", "c", "-p")),
    analog=tuple(zip(_MOBILITY_IMPEDANCE, (CONTROLLED_ACROSS, CONTROLLED_THROUGH))),
    controlled=True)
KINDS[CONTROLLED_THROUGH] = Kind(
    CONTROLLED_THROUGH, "controlled sources", "through = p·control(t), from p to n",
    through=((Term(C, "c", "p"),),),
    analog=tuple(zip(_MOBILITY_IMPEDANCE, (CONTROLLED_THROUGH, CONTROLLED_ACROSS))),
    controlled=True)
# coupled inductors: M·d(through of the other)/dt in each one's T-kind row
KINDS[MUTUAL] = Kind(MUTUAL, "couplings", "M = p: each row gains M·d(other's through)/dt",
                     through=(), couples=2)

# law kinds (B1): the linear part of the stamp here, the law's −g(argument) in row `law_row`
# laid in by netsim.engine.laws; a law's dual exists under the mobility analogy only (B4)
KINDS[LAW_T] = Kind(LAW_T, "laws", "through = g(x), x = ∫(across) from rest",
                    through=((Term(X, "j0", "1"),),), unknowns=("j0", "d"),
                    rows=(Entry("E", "d", "d", "1"), Entry("G", "d", "p0", "-1"),
                          Entry("G", "d", "n0", "1"), Entry("G", "j0", "j0", "1")),
                    law_row="j0", law_arg=(Term(X, "d", "1"),), law_of="x", law_gives="through",
                    state=THROUGH_STORE, analog=(("mobility", LAW_T),))
KINDS[LAW_D] = Kind(LAW_D, "laws", "through = h(across)",
                    through=((Term(X, "j0", "1"),),), unknowns=("j0",),
                    rows=(Entry("G", "j0", "j0", "1"),),
                    law_row="j0", law_arg=_across("1"), law_of="v", law_gives="through",
                    analog=(("mobility", LAW_D),))
KINDS[LAW_A] = Kind(LAW_A, "laws", "∫through = c(across): through = d/dt c(across)",
                    through=((Term(DX, "j0", "1"),),), unknowns=("j0",),
                    rows=(Entry("G", "j0", "j0", "1"),),
                    law_row="j0", law_arg=_across("1"), law_of="v", law_gives="integral",
                    state=ACROSS_STORE, analog=(("mobility", LAW_A),))
LAWS = {A: LAW_A, T: LAW_T, D: LAW_D}      # the law kind of a passive kind

# switched kinds: one own unknown j0, the through variable (a stop's also d, its deflection
# x(p) − x(n) from rest); their law row depends on the mode (netsim.engine.switched)
for _name, _modes, _unknowns in ((STOP, ("free", "contact"), ("j0", "d")),
                                 (FRICTION, ("stuck", "sliding"), ("j0",)),
                                 (DIODE, ("off", "on"), ("j0",)),
                                 (SWITCH, ("open", "closed"), ("j0",))):
    KINDS[_name] = Kind(_name, "switched elements", f"{' / '.join(_modes)}, by mode",
                        through=((Term(X, "j0", "1"),),), unknowns=_unknowns, modes=_modes)
SWITCHED = tuple(k for k, kind in KINDS.items() if kind.modes)

# a controlled source's kind, by the kind of its type (a source driven by a waveform)
CONTROLLED = {ACROSS_SOURCE: CONTROLLED_ACROSS, THROUGH_SOURCE: CONTROLLED_THROUGH}
COUPLERS = tuple(k for k, kind in KINDS.items() if kind.coupler)     # transformer, gyrator

PASSIVE = tuple(k for k, kind in KINDS.items() if kind.passive)      # A, T, D
SOURCES = tuple(k for k, kind in KINDS.items() if kind.drive)        # the two source kinds
TITLE = {k: kind.title for k, kind in KINDS.items()}                 # what `check` shows
