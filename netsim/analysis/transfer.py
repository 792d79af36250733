"""The exact transfer function G(s) of a network from a source to a probe: poles, zeros, gain.
(About 400 lines: G(s) and the checks that keep it exact belong together.)

The transfer function comes from the assembled descriptor system (E, G, B and the probe
maps), reduced exactly to ``ẏ = A·y + Σ_k B_k·u⁽ᵏ⁾``, ``probe = P_y·y + Σ_k P_k·u⁽ᵏ⁾``:

    G(s) = P_y (sI − A)⁻¹ Σ_k b_k sᵏ + Σ_k p_k sᵏ,

a rational function computed without any fitting. The poles are the eigenvalues of A (the
denominator is monic, built from them); the zeros are the poles of the inverse system (the
probe as input, the source as output, reduced by the same exact algorithm), the gain comes
from direct solves of (sE + G)·x = b, and the result is checked against such direct solves
over the band of all poles and zeros; the determinant identity
``c (sI − A)⁻¹ b = [det(sI − A + α·b c) − det(sI − A)] / (α·det(sI − A))`` gives a second
numerator, and the closer of the two is kept (`accuracy` is its error: ~1e-15 for teaching
networks; reports warn above 1e-6, which only very high-order networks reach). Poles and zeros
within ``ZERO_TOL`` of the fastest pole are placed at 0, real parts that are rounding of a
root on the imaginary axis at 0 (`netsim.analysis.modes.on_axis`), and a pole and a zero closer than
``CANCEL_TOL`` (relative) cancel — a mode that the input does not excite or the output does
not see; the `cancelled` attribute lists them and reports say so. The AC sweep never uses the
polynomials: it solves the descriptor system at each frequency (`netsim.analysis.responses`);
modes live in `netsim.analysis.modes`, the choice of input and output in `netsim.analysis.drive`.

The input is the source's drive (or with ``input_as="waveform"`` its own waveform quantity):
see `netsim.analysis.drive`.

A pole at s = 0 (a free mass driven by a force, a displacement read from a velocity input) gives
an infinite DC gain; a numerator of higher degree than the denominator (the force that moves
a mass at a prescribed velocity, m·s) is an improper G(s): both are valid results, reported as
such; only conversions that need a state space (``to_scipy(statespace=True)``) refuse them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, Pos, SimulationError
from .drive import drive_label, output_probe, pick_source, ratio_unit
from .modes import CANCEL_TOL, ZERO_TOL, on_axis, pencil_scale, snapped_eigenvalues
from .responses import Resolvent

TRIM = 1e4 * np.finfo(float).eps   # rounding allowance per coefficient, relative
BALANCE_TOL = 1e-12     # a term below this × the largest one at the pole scale is rounding


@dataclass
class TransferFunction:
    """G(s) = num(s) / den(s), coefficients highest power first, `den` monic.

    Attributes
    ----------
    num, den : ndarray
        Polynomial coefficients (real), highest power first; ``den[0] == 1``.
    poles, zeros : ndarray of complex
        Roots of `den` and `num` (poles straight from the eigenvalues, more accurate).
    input, output : str
        The source name and the probe text.
    input_label, input_unit, output_unit : str
        What the input is (``"v(rail)"``, ``"Y"``) and the ASCII units of input and output.
    cancelled : list of complex
        Pole-zero pairs removed (each value is the pole).
    accuracy : float
        Largest relative difference from direct solves of the network found by the check
        (about 1e-15 for small networks; reports warn above 1e-6).
    """

    num: np.ndarray
    den: np.ndarray
    poles: np.ndarray = None
    zeros: np.ndarray = None
    input: str = ""
    output: str = ""
    input_label: str = ""
    input_unit: str = ""
    output_unit: str = ""
    cancelled: list = field(default_factory=list)
    source_type: str = ""
    accuracy: float = 0.0

    def __post_init__(self):
        self.num = np.atleast_1d(np.asarray(self.num, float))
        self.den = np.atleast_1d(np.asarray(self.den, float))
        nz = np.flatnonzero(self.num)
        self.num = self.num[nz[0]:] if nz.size else np.zeros(1)
        lead = self.den[np.flatnonzero(self.den)[0]]
        self.den = np.trim_zeros(self.den, "f") / lead
        self.num = self.num / lead
        if self.poles is None:
            self.poles = np.roots(self.den) if len(self.den) > 1 else np.zeros(0, complex)
        if self.zeros is None:
            self.zeros = np.roots(self.num) if len(self.num) > 1 and self.num.any() else np.zeros(0, complex)
        self.poles = _sort(np.asarray(self.poles, complex))
        self.zeros = _sort(np.asarray(self.zeros, complex))

    # -- properties
    @property
    def is_zero(self) -> bool:
        """True when the output does not depend on the input at all."""
        return not np.any(self.num)

    @property
    def gain(self) -> float:
        """Leading numerator coefficient k: G(s) = k·Π(s − z)/Π(s − p)."""
        return float(self.num[0])

    @property
    def relative_degree(self) -> int:
        """deg den − deg num: > 0 strictly proper, 0 biproper, < 0 improper."""
        return (len(self.den) - 1) - (len(self.num) - 1)

    @property
    def is_proper(self) -> bool:
        return self.is_zero or self.relative_degree >= 0

    @property
    def poles_at_zero(self) -> int:
        """Number of poles at s = 0 (integrators: a free mass, a displacement of a velocity input)."""
        return int(np.sum(self.poles == 0))

    @property
    def dc_gain(self) -> float:
        """G(0); ±inf with a pole at 0 (sign of the approach from s → 0⁺), 0 with a zero at 0."""
        if self.is_zero:
            return 0.0
        if self.den[-1] != 0:
            return float(self.num[-1] / self.den[-1])
        num0 = self.num[np.flatnonzero(self.num)[-1]]
        return math.copysign(math.inf, num0)

    @property
    def unit(self) -> str:
        """ASCII unit of G: output unit per input unit ("1" when they are equal)."""
        return ratio_unit(self.output_unit, self.input_unit)

    # -- evaluation
    def __call__(self, s):
        """G(s) at complex s (scalar or array), in factored form."""
        s = np.asarray(s, complex)
        if self.is_zero:
            return np.zeros_like(s)
        out = np.full(s.shape, self.gain, complex)
        with np.errstate(divide="ignore", invalid="ignore"):
            for z in self.zeros:
                out = out * (s - z)
            for p in self.poles:
                out = out / (s - p)
        return out

    def freqresp(self, f_hz):
        """Complex frequency response G(j·2π·f) at frequencies `f_hz` (Hz)."""
        return self(2j * np.pi * np.asarray(f_hz, float))

    # -- conversions
    def to_dict(self) -> dict:
        """The contract's ``transfer_function`` JSON object: num, den (monic), poles, zeros."""
        return {"num": [float(c) + 0.0 for c in self.num], "den": [float(c) + 0.0 for c in self.den],
                "poles": [[r.real + 0.0, r.imag + 0.0] for r in self.poles],
                "zeros": [[r.real + 0.0, r.imag + 0.0] for r in self.zeros]}

    def _need_proper(self):
        if not self.is_proper:
            raise SimulationError(f"{self.describe()} is improper (relative degree"
                                  f" {self.relative_degree}): it has no state-space form")

    def to_scipy(self, statespace: bool = False):
        """A ``scipy.signal.TransferFunction`` (or ``StateSpace``; refused if G is improper)."""
        import warnings

        from scipy import signal

        if statespace:
            self._need_proper()
        with warnings.catch_warnings():   # scipy warns about the zeros it pads num with
            warnings.simplefilter("ignore", signal.BadCoefficients)
            if statespace:
                return signal.StateSpace(*signal.tf2ss(self.num, self.den))
            return signal.TransferFunction(self.num, self.den)

    def to_control(self, statespace: bool = False):
        """A python-control ``TransferFunction`` (or ``StateSpace``); needs the `control` package."""
        try:
            import control
        except ImportError:
            raise InputError("python-control is not installed (pip install control)") from None
        tf = control.tf(list(self.num), list(self.den))
        if statespace:
            self._need_proper()
            return control.tf2ss(tf)
        return tf

    def describe(self) -> str:
        """``G(s) = OUTPUT / INPUT``."""
        return f"G(s) = {self.output or 'y'} / {self.input_label or self.input or 'u'}"

    def __str__(self) -> str:
        return f"{self.describe()} = ({poly_text(self.num)}) / ({poly_text(self.den)})"


def _sort(roots):
    """Roots by real part, then imaginary; a double real root that rounding split into a
    conjugate pair with |Im| < 1e-7·|r| (a change far below rounding in the polynomial) is real,
    and a real part below AXIS_TOL·|r| is 0 (`on_axis`)."""
    roots = np.where(np.abs(roots.imag) <= 1e-7 * np.abs(roots), roots.real + 0j, roots)
    roots = on_axis(roots) + 0.0
    return np.array(sorted(roots, key=lambda r: (r.real, r.imag)), complex)


def poly_text(c, var: str = "s", digits: int = 10) -> str:
    """A polynomial as text, highest power first: ``5572.7 s^2 + 77493 s + 269400``."""
    c = np.asarray(c, float)
    deg = len(c) - 1
    parts = []
    for i, a in enumerate(c):
        if a == 0 and len(c) > 1:
            continue
        p = deg - i
        mag = f"{abs(a):.{digits}g}"
        term = mag if p == 0 else ("" if mag == "1" else mag + " ") + (var if p == 1 else f"{var}^{p}")
        parts.append(("- " if a < 0 else "+ ") + term)
    if not parts:
        return "0"
    text = " ".join(parts)
    return text[2:] if text.startswith("+ ") else "-" + text[2:]


def transfer_function(net, input=None, output=None, *, input_as: str = "drive",
                      pos: Pos | None = None) -> TransferFunction:
    """The exact transfer function from a source to a probe of a network.

    Parameters
    ----------
    net : Network
        From `netsim.load`.
    input : str, optional
        Source element name; default: the network's only source.
    output : str or Probe, optional
        Probe text such as ``"v(body)"``; default: the netlist's first probe.
    input_as : {"drive", "waveform"}
        ``"drive"``: the input is what the source imposes (velocity for a displacement_source);
        ``"waveform"``: the source's own waveform quantity (displacement), G multiplied by s^d.
    pos : Pos, optional
        Where `input`/`output` were written, for error messages.

    A network with laws or switched elements is linearised at its operating point first
    (`netsim.analysis.linearise.linear_io`; `netsim tf --at rest` passes the linearised one).
    """
    if input_as not in ("drive", "waveform"):
        raise InputError(f"input_as must be 'drive' or 'waveform', not {input_as!r}", pos)
    from .linearise import linear_io

    _lin, net, input, output = linear_io(net, None, input, output, pos)
    src, j = pick_source(net, input, pos)
    probe = output_probe(net, output, pos, src)
    from ..engine.signals import prepare

    prep = prepare(net, [probe])
    system, red, pm = prep.system, prep.red, prep.probe_map
    num, den, poles, zeros, acc = _rational(system, red, pm, j)
    label, unit = drive_label(net, src)
    d = src.etype.derivative
    if input_as == "waveform" and d:
        label, unit = src.name, src.etype.unit
        if num.any():
            num, zeros = np.concatenate([num, np.zeros(d)]), np.concatenate([zeros, np.zeros(d)])
    num, den, poles, zeros, gone = _cancel(num, den, poles, zeros)
    return TransferFunction(num, den, poles, zeros, src.name, probe.text, label, unit, probe.unit,
                            gone, src.etype.name, acc)


class _Direct:
    """G(s) of source column j and probe row 0 by a direct solve of (sE + G) x = b (equilibrated)."""

    def __init__(self, system, j):
        self.x = Resolvent(system, j)
        self.cx, self.cd = system.Cx.toarray()[0], system.Cd.toarray()[0]
        du1 = system.Du1.toarray()[0, j] if getattr(system, "Du1", None) is not None else 0.0
        self.d = (system.Du.toarray()[0, j], du1)

    def __call__(self, s):
        """(G(s), the size of its terms): a G far below its terms is rounding of a G ≡ 0."""
        try:
            x = self.x(s)
        except np.linalg.LinAlgError:
            from ..errors import SimulationError

            raise SimulationError(f"the network's equations are singular at s = {s:.6g} 1/s (element"
                                  " values too far apart for double precision?)") from None
        row = self.cx + s * self.cd
        d = self.d[0] + s * self.d[1]
        return row @ x + d, np.abs(row).sum() * np.abs(x).max(initial=0.0) + abs(d)


def _rational(system, red, pm, j):
    """num, den (monic), poles, zeros of G(s) and its accuracy (largest relative error found).

    Poles are the eigenvalues of the reduced A. The numerator has two candidates: k·Π(s − z),
    with z the poles of the inverse system (probe as input, source as output, reduced by the
    same exact shuffle algorithm) and k from direct solves of the descriptor system at three
    points (which must agree to 1e-6); and the determinant identity. Each is checked against
    direct solves over the band of all poles and zeros; the closer one is kept.
    """
    lam, raw, norm = snapped_eigenvalues(red.A)
    if lam.size and norm <= ZERO_TOL * pencil_scale(system):
        lam, norm = np.zeros_like(lam), 0.0     # A is rounding of 0 (a mass held by two
                                                # across sources): every pole at 0
    den = np.real(np.poly(lam)) if lam.size else np.ones(1)
    direct = _Direct(system, j)
    nzp = np.abs(lam[lam != 0])
    w = float(np.exp(np.mean(np.log(nzp)))) if nzp.size else (norm or pencil_scale(system))
    pts = w * np.array([0.53, 1.7, 3.1]) * np.exp(1j * np.array([1.0, 1.3, 0.7]))
    g, size = zip(*(direct(s) for s in pts))
    if all(abs(gi) <= 1e-13 * si for gi, si in zip(g, size)):
        return np.zeros(1), np.ones(1), np.zeros(0, complex), np.zeros(0, complex), 0.0
    cands = []
    zeros = _inverse_poles(system, j, max(np.abs(lam).max(initial=0.0), norm) or w)
    if zeros is not None:
        ks = [gi * np.prod(s - lam) / np.prod(s - zeros) for gi, s in zip(g, pts)]
        k = np.mean(ks)
        if max(abs(x - k) for x in ks) <= 1e-6 * abs(k):
            cands.append((k.real * np.atleast_1d(np.real(np.poly(zeros))), zeros))
    bks = [(kk, B[:, j]) for kk, B in enumerate(red.Bk) if np.any(B[:, j])]
    pks = [(kk, P[0, j]) for kk, P in pm.Pk if P[0, j] != 0]
    num = _det_numerator(red.A, bks, pm.Py[0], pks, lam, raw, norm, den, w)
    cands.append((num, np.roots(num) if len(num) > 1 else np.zeros(0, complex)))
    band = np.concatenate([lam] + [z for _, z in cands])
    scored = [(_accuracy(direct, n_, lam, z, band, w), i, n_, z) for i, (n_, z) in enumerate(cands)]
    acc, _i, num, zeros = min(scored, key=lambda t: (t[0], t[1]))
    return num, den, lam, zeros, acc


def _inverse_poles(system, j, scale):
    """Zeros of G: poles of the system with the probe as input and the source as output."""
    from ..engine.reduce import reduce_system

    E, G = system.E.toarray(), system.G.toarray()
    n = E.shape[0]
    du1 = system.Du1.toarray()[0, j] if getattr(system, "Du1", None) is not None else 0.0
    Ei = np.block([[E, np.zeros((n, 1))], [system.Cd.toarray()[:1], np.array([[du1]])]])
    Gi = np.block([[G, -system.B.toarray()[:, j:j + 1]],
                   [system.Cx.toarray()[:1], system.Du.toarray()[:1, j:j + 1]]])
    try:
        A = reduce_system(Ei, Gi, np.eye(n + 1)[:, -1:]).A
    except SimulationError:
        return None
    z = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
    return on_axis(np.where(np.abs(z) <= ZERO_TOL * max(scale, np.abs(z).max(initial=0.0)), 0.0, z), A)


def _accuracy(direct, num, poles, zeros, band, w):
    """Largest relative difference of k·Π(s − z)/Π(s − p) from direct solves, over the band
    spanned by the magnitudes of the roots in `band` (a decade beyond each end)."""
    mags = np.abs(band)
    mags = mags[(mags > 0) & np.isfinite(mags)]
    lo, hi = (mags.min() / 10, mags.max() * 10) if mags.size else (w / 10, w * 10)
    worst = 0.0
    for s in np.geomspace(lo, hi, 24) * np.exp(0.45j * np.pi):
        g, size = direct(s)
        if abs(g) <= 1e-10 * size:     # the direct value itself is not accurate here
            continue
        approx = num[0] * np.prod(s - zeros) / np.prod(s - poles)
        worst = max(worst, abs(approx - g) / abs(g))
    return float(worst)


def _det_numerator(A, bks, c, pks, lam, raw, norm, den, w):
    """The numerator from det(sI − A + α·b c) − det(sI − A) per input order, trimmed to rounding."""
    r = A.shape[0]
    den_raw = np.real(np.poly(raw)) if r else np.ones(1)
    ref = np.real(np.poly(-np.abs(lam))) if r else np.ones(1)
    num, err = np.zeros(1), np.zeros(1)
    shift = lambda v, k: np.concatenate([v, np.zeros(k)])  # noqa: E731  (v·sᵏ)
    cn = np.linalg.norm(c)
    for k, b in bks:
        if r == 0 or cn == 0:
            continue
        alpha = (norm or 1.0) / (np.linalg.norm(b) * cn)
        lb = np.linalg.eigvals(A - alpha * np.outer(b, c))
        nk = (np.real(np.poly(lb)) - den_raw)[1:] / alpha
        ek = TRIM * (np.real(np.poly(-np.abs(lb))) + ref)[1:] / alpha
        num, err = np.polyadd(num, shift(nk, k)), np.polyadd(err, shift(ek, k))
    for k, p in pks:
        num = np.polyadd(num, shift(p * den, k))
        err = np.polyadd(err, shift(TRIM * abs(p) * ref, k))
    err = np.concatenate([np.zeros(len(num) - len(err)), err])[-len(num):]
    num = np.where(np.abs(num) <= err, 0.0, num)
    terms = np.abs(num) * w ** np.arange(len(num) - 1, -1, -1.0)   # negligible near the poles
    num = np.where(terms <= BALANCE_TOL * terms.max(initial=0.0), 0.0, num)
    nz = np.flatnonzero(num)
    return num[nz[0]:] if nz.size else np.zeros(1)


def _cancel(num, den, poles, zeros):
    """Remove pole-zero pairs closer than CANCEL_TOL (relative); rebuild the polynomials."""
    if not np.any(num):
        return np.zeros(1), np.ones(1), np.zeros(0, complex), np.zeros(0, complex), list(poles)
    poles, zeros = list(poles), list(zeros)
    gone = []
    for z in sorted(zeros, key=abs):
        if not poles:
            break
        i = int(np.argmin([abs(p - z) for p in poles]))
        p = poles[i]
        if abs(p - z) <= CANCEL_TOL * max(abs(p), abs(z)):
            gone.append(complex(p))
            poles.pop(i)
            zeros.remove(z)
    if gone:
        k = num[0]
        num = k * np.real(np.poly(zeros)) if zeros else np.array([k])
        den = np.real(np.poly(poles)) if poles else np.ones(1)
    return num, den, np.array(poles, complex), np.array(zeros, complex), gone
